#include "sim/circle_scan.hpp"

#include <gtest/gtest.h>
#include <healpix_cxx/healpix_base.h>

#include <cmath>
#include <numbers>
#include <set>

namespace mm::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

CircleScanParams small_test_scan() {
  CircleScanParams p = CircleScanParams::small_circles();
  p.nside = 128;
  p.circles = 12;
  p.revolutions = 2;
  p.samples_per_revolution = 1000;
  return p;
}

TEST(CircleScan, SampleAndIntervalCountsFollowTheParameters) {
  CircleScanParams p = small_test_scan();
  const Scan one = circle_scan(p, Polariser::fast);
  EXPECT_EQ(one.n_samples(), 12u * 2u * 1000u);
  EXPECT_EQ(one.n_intervals(), 1u);
  p.interval_per_circle = true;
  const Scan per = circle_scan(p, Polariser::slow);
  EXPECT_EQ(per.n_samples(), 4u * 12u * 2u * 1000u);  // slow: the scan four times
  ASSERT_EQ(per.n_intervals(), 4u * 12u);              // one per circle and repetition
  for (std::size_t j = 0; j <= per.n_intervals(); ++j) EXPECT_EQ(per.interval_begin[j], j * 2000u);
  EXPECT_EQ(circle_scan_size(p, Polariser::slow).samples, per.n_samples());
  EXPECT_EQ(circle_scan_size(p, Polariser::slow).intervals, per.n_intervals());
}

TEST(CircleScan, EachCircleHasTheRequestedRadiusAroundItsCentre) {
  const CircleScanParams p = small_test_scan();
  const Scan s = circle_scan(p, Polariser::fast);
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const double tol = hp.max_pixrad();
  const std::size_t per_circle = 2000;
  for (int c = 0; c < p.circles; ++c) {
    const double lon = circle_centre_lon_deg(p, c) * kDeg;
    const vec3 centre(std::cos(lon), std::sin(lon), 0);
    vec3 mean(0, 0, 0);
    for (std::size_t t = c * per_circle; t < (c + 1) * per_circle; ++t) {
      const vec3 v = hp.pix2vec(static_cast<int>(s.pixels[t]));
      ASSERT_NEAR(std::acos(std::min(1.0, dotprod(v, centre))), p.radius_deg * kDeg, tol) << "circle " << c;
      mean += v;
    }
    // The circle's pixels average to a vector along its centre.
    mean.Normalize();
    EXPECT_LT(std::acos(std::min(1.0, dotprod(mean, centre))), tol) << "circle " << c;
  }
}

TEST(CircleScan, CentresAreSpreadEvenlyOverTheSpan) {
  CircleScanParams p = small_test_scan();
  p.centres_span_deg = 60;
  p.first_centre_lon_deg = 10;
  EXPECT_DOUBLE_EQ(circle_centre_lon_deg(p, 0), 10);
  EXPECT_DOUBLE_EQ(circle_centre_lon_deg(p, 11), 70);
  p.centres_span_deg = 360;  // all round: the last centre does not repeat the first
  EXPECT_DOUBLE_EQ(circle_centre_lon_deg(p, 11), 10 + 330);
}

// The first K of a 2048-circle pattern are its first K circles, sample for
// sample: the same centres, so the same pixels.
TEST(CircleScan, AConsecutiveLayoutIsTheFirstCirclesOfTheWholePattern) {
  CircleScanParams whole = small_test_scan();
  whole.circles = 2048;
  whole.centres_span_deg = 180;
  CircleScanParams first = whole;
  first.circles = 8;
  first.layout = CircleLayout::consecutive;
  first.pattern_circles = 2048;
  for (int c = 0; c < 8; ++c) EXPECT_DOUBLE_EQ(circle_centre_lon_deg(first, c), circle_centre_lon_deg(whole, c));
  EXPECT_NEAR(circle_centre_lon_deg(first, 7), 7 * 180.0 / 2047, 1e-12);
  whole.circles = 8;  // only the first 8 of the whole scan, generated
  whole.layout = CircleLayout::consecutive;
  const Scan a = circle_scan(first, Polariser::fast);
  EXPECT_EQ(a.pixels, circle_scan(whole, Polariser::fast).pixels);
  // Spread, the same 8 circles span all 180 degrees.
  first.layout = CircleLayout::spread;
  EXPECT_DOUBLE_EQ(circle_centre_lon_deg(first, 7), 180);
  // The pixel estimate follows the 0.62 degrees the consecutive centres cover.
  first.layout = CircleLayout::consecutive;
  const std::set<int64_t> distinct(a.pixels.begin(), a.pixels.end());
  const auto estimate = static_cast<double>(circle_scan_size(first, Polariser::fast).pixels_estimate);
  EXPECT_LT(std::abs(estimate - static_cast<double>(distinct.size())), 0.5 * static_cast<double>(distinct.size()));
}

TEST(CircleScan, CountingPixelsWithoutAllocatingAgreesWithTheScan) {
  const CircleScanParams p = small_test_scan();
  const Scan s = circle_scan(p, Polariser::fast);
  const std::set<int64_t> distinct(s.pixels.begin(), s.pixels.end());
  EXPECT_EQ(count_observed_pixels(p), distinct.size());
}

TEST(CircleScan, MediumPolariserTurnsAfterEachRevolution) {
  const CircleScanParams p = small_test_scan();
  const Scan s = circle_scan(p, Polariser::medium);
  for (std::size_t t = 0; t < s.n_samples(); ++t)
    ASSERT_DOUBLE_EQ(s.psi_rad[t], std::numbers::pi / 4 * static_cast<double>((t / 1000) % 4)) << "sample " << t;
}

TEST(CircleScan, DefaultsGiveThePapersPixelCounts) {
  // Table 1: 20585 pixels for case 2 and 998836 for case 3; within 10 %.
  const auto small = count_observed_pixels(CircleScanParams::small_circles());
  EXPECT_NEAR(static_cast<double>(small), 20585, 2058.5);
  EXPECT_NEAR(static_cast<double>(circle_scan_size(CircleScanParams::small_circles(), Polariser::fast).samples), 2.0e6,
              0.05e6);
  CircleScanParams full = CircleScanParams::big_circles();
  full.nside = 512;
  full.circles = 2048;
  full.samples_per_revolution = 62500;
  EXPECT_EQ(circle_scan_size(full, Polariser::fast).samples, 2'048'000'000u);
  EXPECT_EQ(circle_scan_size(full, Polariser::fast).intervals, 2048u);
  const auto big = count_observed_pixels(full);
  EXPECT_NEAR(static_cast<double>(big), 998836, 99883.6);
  std::printf("case 2: %zu pixels, case 3 at full size: %zu pixels\n", small, big);
}

}  // namespace
}  // namespace mm::sim
