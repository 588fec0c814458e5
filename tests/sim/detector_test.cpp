#include "sim/detector.hpp"

#include <gtest/gtest.h>
#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/pointing.h>

#include <cmath>
#include <numbers>

#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"

namespace mm::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Detector, ItLooksAtItsOffsetsLengthFromTheBoresightTowardsItsDirection) {
  // An orthonormal frame away from the coordinate axes.
  vec3 b(0.3, -0.5, 0.8);
  b.Normalize();
  vec3 x = crossprod(vec3(0, 0, 1), b);
  x.Normalize();
  const vec3 y = crossprod(b, x);
  for (const auto& [ox, oy] : {std::pair{1.5, 0.0}, {0.0, -2.0}, {0.7, 0.4}, {-3.0, 2.5}}) {
    const Detector d{.offset_x_deg = ox, .offset_y_deg = oy};
    const vec3 v = detector_direction(d, b, x, y);
    EXPECT_NEAR(v.Length(), 1.0, 1e-15);
    EXPECT_NEAR(std::acos(dotprod(v, b)) / kDeg, std::hypot(ox, oy), 1e-9) << ox << ", " << oy;
    // Its tangent-plane direction is the offset's: (v·x, v·y) ∥ (ox, oy).
    EXPECT_NEAR(std::atan2(dotprod(v, y), dotprod(v, x)), std::atan2(oy, ox), 1e-12) << ox << ", " << oy;
  }
  const vec3 same = detector_direction(Detector{.psi_deg = 30}, b, x, y);
  EXPECT_EQ(same.x, b.x);
  EXPECT_EQ(same.y, b.y);
  EXPECT_EQ(same.z, b.z);
}

GridScanParams small_grid() {
  GridScanParams p;
  p.nside = 128;
  p.lines = 16;
  p.passes = 2;
  p.patch_deg = 8;
  p.scan_speed_deg_s = 2;
  return p;
}

// The telescope's frame does not turn with the grid's scan: a detector 2°
// north of the boresight sees, at every sample, the point 2° north of it,
// so its scan is the boresight's scan of a patch centred 2° further north.
TEST(Detector, OnTheGridAnOffsetNorthShiftsTheWholeScanNorth) {
  const GridScanParams p = small_grid();
  GridScanParams north = p;
  north.center_lat_deg += 2;
  const Scan shifted = grid_scan(p, Polariser::fast, Detector{.offset_y_deg = 2});
  const Scan reference = grid_scan(north, Polariser::fast);
  ASSERT_EQ(shifted.n_samples(), reference.n_samples());
  std::size_t same = 0;
  for (std::size_t t = 0; t < shifted.n_samples(); ++t) same += shifted.pixels[t] == reference.pixels[t] ? 1 : 0;
  // Only a sample on a pixel boundary, within round-off, may differ.
  EXPECT_GE(static_cast<double>(same), 0.999 * static_cast<double>(shifted.n_samples()));
  const Scan boresight = grid_scan(p, Polariser::fast);
  std::size_t moved = 0;
  for (std::size_t t = 0; t < shifted.n_samples(); ++t) moved += shifted.pixels[t] != boresight.pixels[t] ? 1 : 0;
  EXPECT_EQ(moved, shifted.n_samples());  // 2° is several pixels at nside 128
}

// A spinning focal plane carries its frame along the circle: a detector
// offset to the left of the motion traces a circle of radius r ∓ |y| around
// the same centre, the same sign at every sample.
TEST(Detector, OnCirclesAnOffsetAcrossTheMotionChangesTheCirclesRadius) {
  CircleScanParams p = CircleScanParams::small_circles();
  p.nside = 256;
  p.circles = 1;
  p.revolutions = 1;
  p.samples_per_revolution = 2000;
  p.first_centre_lon_deg = 0;
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const double pixel_deg = std::sqrt(4 * std::numbers::pi / static_cast<double>(hp.Npix())) / kDeg;
  const vec3 centre(1, 0, 0);
  for (const double y : {1.0, -1.0}) {
    const Scan s = circle_scan(p, Polariser::fast, 0, 1, Detector{.offset_y_deg = y});
    double lo = 180, hi = 0;
    for (int64_t pix : s.pixels) {
      const double r = std::acos(dotprod(hp.pix2vec(static_cast<int>(pix)), centre)) / kDeg;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    // The left of the motion is the side away from the centre or towards it;
    // which one, the sign of y decides, and every sample agrees.
    const double expected = (lo + hi) / 2 > p.radius_deg ? p.radius_deg + std::abs(y) : p.radius_deg - std::abs(y);
    EXPECT_NEAR(lo, expected, pixel_deg) << y;
    EXPECT_NEAR(hi, expected, pixel_deg) << y;
    EXPECT_GT(std::abs((lo + hi) / 2 - p.radius_deg), 0.5) << y;
  }
  const Scan in = circle_scan(p, Polariser::fast, 0, 1, Detector{.offset_y_deg = 1});
  const Scan out = circle_scan(p, Polariser::fast, 0, 1, Detector{.offset_y_deg = -1});
  const double r_in = std::acos(dotprod(hp.pix2vec(static_cast<int>(in.pixels[0])), centre)) / kDeg;
  const double r_out = std::acos(dotprod(hp.pix2vec(static_cast<int>(out.pixels[0])), centre)) / kDeg;
  EXPECT_GT(std::abs(r_in - r_out), 1.5);  // opposite sides: 2° apart
}

TEST(Detector, ItsPolariserAngleIsAddedToTheSchedulesExactly) {
  const GridScanParams p = small_grid();
  for (const Polariser pol : {Polariser::fast, Polariser::medium, Polariser::fixed}) {
    const Scan base = grid_scan(p, pol);
    const Scan turned = grid_scan(p, pol, Detector{.psi_deg = 22.5});
    ASSERT_EQ(base.n_samples(), turned.n_samples());
    EXPECT_EQ(base.pixels, turned.pixels);  // no offset: the boresight's pixels
    for (std::size_t t = 0; t < base.n_samples(); ++t)
      ASSERT_EQ(turned.psi_rad[t], base.psi_rad[t] + 22.5 * kDeg) << to_string(pol) << " sample " << t;
  }
  for (double psi : grid_scan(p, Polariser::fixed, Detector{.psi_deg = 45}).psi_rad) ASSERT_EQ(psi, 45 * kDeg);
}

TEST(Detector, CountingObservedPixelsCoversEveryDetector) {
  CircleScanParams p = CircleScanParams::small_circles();
  p.nside = 128;
  p.circles = 4;
  p.revolutions = 1;
  p.samples_per_revolution = 2000;
  const std::vector<Detector> two{Detector{}, Detector{.offset_y_deg = 3}};
  const std::size_t one = count_observed_pixels(p), both = count_observed_pixels(p, two);
  EXPECT_EQ(count_observed_pixels(p, std::vector<Detector>{Detector{}}), one);
  EXPECT_GT(both, one + one / 2);  // a second ring 3° away: nearly twice the pixels
}

}  // namespace
}  // namespace mm::sim
