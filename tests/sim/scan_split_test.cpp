#include <gtest/gtest.h>

#include "sim/circle_scan.hpp"
#include "sim/observation.hpp"
#include "sim/scan.hpp"

namespace mm::sim {
namespace {

TEST(SplitIntervals, AssignsEveryIntervalOnceInContiguousBalancedParts) {
  const std::vector<std::size_t> begin{0, 100, 200, 300, 400, 500, 600};  // 6 equal intervals
  const auto b = split_intervals(begin, 3);
  EXPECT_EQ(b, (std::vector<std::size_t>{0, 2, 4, 6}));
  // Unequal lengths: balanced by samples, not by count.
  const std::vector<std::size_t> skew{0, 1000, 1010, 1020, 1030, 2000};
  const auto s = split_intervals(skew, 2);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.front(), 0u);
  EXPECT_EQ(s.back(), 5u);
  EXPECT_EQ(s[1], 1u);  // the first interval alone holds half the samples
}

TEST(SplitIntervals, MoreProcessesThanIntervalsLeavesSomeEmpty) {
  const std::vector<std::size_t> begin{0, 10, 20};
  const auto b = split_intervals(begin, 5);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t r = 0; r + 1 < b.size(); ++r) EXPECT_LE(b[r], b[r + 1]);
  EXPECT_EQ(b.back(), 2u);
  std::size_t held = 0;
  for (std::size_t r = 0; r + 1 < b.size(); ++r) held += b[r + 1] - b[r];
  EXPECT_EQ(held, 2u);
}

TEST(SliceIntervals, KeepsTheSamplesAndTheNoiseOfTheWholeScan) {
  CircleScanParams p = CircleScanParams::big_circles();
  p.nside = 32;
  p.circles = 5;
  p.revolutions = 1;
  p.samples_per_revolution = 256;
  const Scan whole = circle_scan(p, Polariser::fast);
  const Scan part = slice_intervals(whole, 2, 4);
  EXPECT_EQ(part.first_interval, 2u);
  ASSERT_EQ(part.n_intervals(), 2u);
  ASSERT_EQ(part.n_samples(), 512u);
  for (std::size_t t = 0; t < part.n_samples(); ++t) ASSERT_EQ(part.pixels[t], whole.pixels[512 + t]);
  // Noise keyed by the whole scan's interval index: the same as in the whole.
  const std::vector<NoiseParams> models(5, {8.8e-10, 1.0, 50.0});
  std::vector<double> all(whole.n_samples(), 0.0), mine(part.n_samples(), 0.0);
  add_noise(all, whole, models, 3, 0);
  add_noise(mine, part, {models[2], models[3]}, 3, 0);
  for (std::size_t t = 0; t < mine.size(); ++t) ASSERT_EQ(mine[t], all[512 + t]);
  EXPECT_THROW(slice_intervals(whole, 3, 6), std::invalid_argument);
}

TEST(CircleScan, GeneratingAShareAloneGivesTheSliceOfTheWholeScan) {
  CircleScanParams p = CircleScanParams::big_circles();
  p.nside = 32;
  p.circles = 5;
  p.revolutions = 2;
  p.samples_per_revolution = 130;  // not a multiple of 4: the fast schedule's phase matters
  for (Polariser pol : {Polariser::fast, Polariser::medium, Polariser::slow}) {
    const Scan whole = circle_scan(p, pol);
    for (auto [first, last] : {std::pair<std::size_t, std::size_t>{0, 2}, {2, 5}, {3, 3}, {1, whole.n_intervals()}}) {
      const Scan alone = circle_scan(p, pol, first, last), cut = slice_intervals(whole, first, last);
      EXPECT_EQ(alone.pixels, cut.pixels) << to_string(pol) << " [" << first << ", " << last << ")";
      EXPECT_EQ(alone.psi_rad, cut.psi_rad) << to_string(pol) << " [" << first << ", " << last << ")";
      EXPECT_EQ(alone.interval_begin, cut.interval_begin);
      EXPECT_EQ(alone.first_interval, first);
    }
  }
}

}  // namespace
}  // namespace mm::sim
