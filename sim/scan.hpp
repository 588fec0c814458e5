#pragma once
// The output of a scanning strategy: where each sample points, the polariser
// angle, and the split of the samples into stationary intervals.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace mm::sim {

struct Scan {
  int nside = 0;                           // HEALPix resolution of `pixels`, RING ordering
  std::vector<int64_t> pixels;             // (n_samples) pixel seen by each sample
  std::vector<double> psi_rad;             // (n_samples) polariser angle φ_t
  std::vector<std::size_t> interval_begin; // (n_intervals + 1) sample offsets of the stationary intervals
  std::size_t first_interval = 0;          // index of interval 0 in the whole scan (a process's share)

  std::size_t n_samples() const { return pixels.size(); }
  std::size_t n_intervals() const { return interval_begin.size() - 1; }
};

// Receives a scan's samples block by block, in time order: each block's
// pixels and polariser angles (the spans are valid during the call only).
// The generators stream through it, so that a consumer building the pointing
// and the TOD as the samples come never holds the scan's per-sample arrays
// whole (16 B a sample).
using SampleSink = std::function<void(std::span<const int64_t> pixels, std::span<const double> psi_rad)>;

// Gathers samples one at a time into blocks of kSamples and hands each full
// block, and the last one on finish(), to a sink.
class SampleBlocks {
 public:
  static constexpr std::size_t kSamples = 65536;
  explicit SampleBlocks(const SampleSink& sink);
  void push(int64_t pixel, double psi_rad) {
    pixels_.push_back(pixel);
    psi_.push_back(psi_rad);
    if (pixels_.size() == kSamples) flush();
  }
  // Hands over what is left; returns the samples pushed in all.
  std::size_t finish();

 private:
  void flush();
  const SampleSink& sink_;
  std::vector<int64_t> pixels_;
  std::vector<double> psi_;
  std::size_t handed_ = 0;
};

// The sink that appends every block to a Scan's arrays (the whole scan held).
SampleSink append_to(Scan& scan);

// Intervals [first, last) of a scan, as a scan of their own: the share of one
// process (docs/method.md, "Parallel layout"). Its noise keys stay those of the whole scan.
Scan slice_intervals(const Scan& scan, std::size_t first, std::size_t last);

// Splits n intervals of the given lengths into `parts` contiguous ranges of
// nearly equal sample counts: part r holds [bounds[r], bounds[r + 1]).
// Parts may be empty when there are more parts than intervals.
std::vector<std::size_t> split_intervals(const std::vector<std::size_t>& interval_begin, int parts);

// Sizes of a scan known before anything is allocated (for `mapmaker check`).
struct ScanSize {
  std::size_t samples = 0;
  std::size_t intervals = 0;
  std::size_t pixels_estimate = 0;  // observed pixels, from the covered area
};

}  // namespace mm::sim
