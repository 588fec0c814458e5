#pragma once
// The maximal runs of equal pixel index in P's samples: consecutive samples
// see one pixel for 8 on average at case 1, 31 on the paper-size circles. The
// tabled IQU kernels take their segments from here instead of finding each
// run's end sample by sample, which costs a mispredicted branch a run
// (pointing_kernels.hpp).
//
// Memory: 8 B a run (first sample, pixel); held only where runs average at
// least kMinMeanLength samples, so never more than 2 B a sample.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace mm {

class PixelRuns {
 public:
  static constexpr std::size_t kMinMeanLength = 4;
  static constexpr std::size_t kMaxSamples = 0xFFFFFFFFu;  // the first samples are uint32

  PixelRuns() = default;
  // pix: (n_samples) local pixel index of each sample, −1 where excluded.
  // Empty where runs are shorter than kMinMeanLength on average or the samples
  // outnumber a uint32 (the kernels then walk the samples themselves).
  static PixelRuns of(std::span<const int32_t> pix);
  // The number of maximal runs of equal index in pix (0 when empty).
  static std::size_t count(std::span<const int32_t> pix);
  // Whether `of` holds runs, `runs` of them over n samples.
  static bool held(std::size_t runs, std::size_t n) {
    return n > 0 && n < kMaxSamples && runs * kMinMeanLength <= n;
  }
  // What `runs` held runs take: a first sample and a pixel each, and the end.
  static std::size_t bytes_of(std::size_t runs) { return sizeof(uint32_t) * (runs + 1) + sizeof(int32_t) * runs; }

  bool empty() const { return pixel_.empty(); }
  std::size_t size() const { return pixel_.size(); }
  // (size() + 1) first sample of each run, then n_samples.
  const uint32_t* starts() const { return start_.data(); }
  // (size()) pixel index of each run; neighbouring runs differ.
  const int32_t* pixels() const { return pixel_.data(); }
  // The run that holds sample t (t < n_samples).
  std::size_t run_of(std::size_t t) const;
  std::size_t bytes() const { return empty() ? 0 : bytes_of(size()); }

 private:
  std::vector<uint32_t> start_;
  std::vector<int32_t> pixel_;
};

}  // namespace mm
