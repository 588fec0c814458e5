#include "plots/map_projection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mm::plots {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double rad = pi / 180;

TEST(MapProjection, MollweideCentreIsTheCentralLongitudeOnTheEquator) {
  const auto p = MapProjection::mollweide(40 * rad, 800);
  const auto d = p.plane_to_sky(0, 0);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->theta, pi / 2, 1e-12);
  EXPECT_NEAR(d->phi, 40 * rad, 1e-12);
}

TEST(MapProjection, MollweideLongitudeGrowsToTheLeft) {
  const auto p = MapProjection::mollweide(0, 800);
  const auto left = p.plane_to_sky(-1, 0);  // a quarter of the width left of the centre: longitude +90°
  ASSERT_TRUE(left);
  EXPECT_NEAR(left->phi, 90 * rad, 1e-12);
}

TEST(MapProjection, MollweideCornersAreOutside) {
  const auto p = MapProjection::mollweide(0, 800);
  EXPECT_FALSE(p.cell_direction(0, 0));
  EXPECT_FALSE(p.cell_direction(799, 399));
  EXPECT_TRUE(p.cell_direction(400, 200));
}

TEST(MapProjection, ForwardThenInverseReturnsTheDirection) {
  for (const auto& p : {MapProjection::mollweide(-70 * rad, 800),
                        MapProjection::lonlat_box(-20 * rad, 30 * rad, -10 * rad, 25 * rad, 600)})
    for (double lon : {-170.0, -45.0, 0.0, 12.5, 100.0})
      for (double lat : {-80.0, -30.0, 0.0, 5.0, 60.0}) {
        double x = 0, y = 0;
        p.sky_to_plane(lon * rad, lat * rad, x, y);
        const auto d = p.plane_to_sky(x, y);
        ASSERT_TRUE(d);
        EXPECT_NEAR(d->theta, pi / 2 - lat * rad, 1e-9) << lon << ", " << lat;
        EXPECT_NEAR(std::remainder(d->phi - lon * rad, 2 * pi), 0, 1e-9) << lon << ", " << lat;
      }
}

TEST(MapProjection, MollweideCellsHaveEqualSkyArea) {
  const auto p = MapProjection::mollweide(0, 800);
  // 4π sr over the π/4 of the raster inside the ellipse.
  EXPECT_NEAR(p.cell_area_sr() * 800 * 400 * pi / 4, 4 * pi, 1e-9);
}

}  // namespace
}  // namespace mm::plots
