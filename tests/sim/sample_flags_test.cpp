#include "sim/sample_flags.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mm::sim {
namespace {

// The share of samples flagged at random is the probability asked for,
// within 4 standard deviations of a binomial count.
TEST(SampleFlags, RandomFlagsHitTheAskedFraction) {
  const FlagParams f{0.1, 0, 1000, 0};
  const std::size_t n = 200000;
  std::size_t k = 0;
  for (std::size_t t = 0; t < n; ++t) k += is_flagged(f, 7, t);
  const double sd = std::sqrt(n * 0.1 * 0.9);
  EXPECT_NEAR(static_cast<double>(k), 0.1 * n, 4 * sd);
}

// Chunks: runs of exactly chunk_samples consecutive samples, one per window
// of chunk_samples / chunk_fraction, so that they cover chunk_fraction.
TEST(SampleFlags, ChunksAreRunsOfTheirLengthCoveringTheirShare) {
  const FlagParams f{0, 0.05, 400, 0};
  const std::size_t n = 8000 * 50;  // 50 windows of 8000
  std::vector<std::size_t> runs;
  std::size_t run = 0, k = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (is_flagged(f, 3, t)) {
      ++run;
      ++k;
    } else if (run > 0) {
      runs.push_back(run);
      run = 0;
    }
  }
  if (run > 0) runs.push_back(run);
  EXPECT_EQ(k, 50u * 400u);
  // Two chunks can touch across a window boundary: every run is a multiple of 400.
  for (const std::size_t r : runs) EXPECT_EQ(r % 400, 0u) << r;
}

// The flags are a function of (seed, sample index): a share flagged from its
// own first sample is the whole's slice, whatever the split.
TEST(SampleFlags, ASharesFlagsAreTheWholesSlice) {
  const FlagParams f{0.05, 0.1, 50, 0};
  std::vector<int64_t> whole(5000, 1), second(whole.begin() + 1733, whole.end());
  const std::size_t all = flag_pixels(f, 9, 0, whole);
  const std::size_t part = flag_pixels(f, 9, 1733, second);
  EXPECT_GT(all, part);
  for (std::size_t i = 0; i < second.size(); ++i) ASSERT_EQ(second[i], whole[1733 + i]) << i;
  // Another seed, other flags.
  std::vector<int64_t> other(5000, 1);
  flag_pixels(f, 10, 0, other);
  EXPECT_NE(other, whole);
}

TEST(SampleFlags, NoneByDefault) {
  std::vector<int64_t> p(100, 3);
  EXPECT_EQ(flag_pixels(FlagParams{}, 1, 0, p), 0u);
  EXPECT_EQ(p, std::vector<int64_t>(100, 3));
}

}  // namespace
}  // namespace mm::sim
