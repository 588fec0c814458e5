#include "plots/map_raster.hpp"

#include <gtest/gtest.h>
#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/pointing.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace mm::plots {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double rad = pi / 180;

// The raster cell whose area holds plane point (x, y).
std::size_t cell_at(const MapProjection& p, double x, double y) {
  const int i = static_cast<int>((x - p.x_lo()) / (p.x_hi() - p.x_lo()) * p.width());
  const int j = static_cast<int>((y - p.y_lo()) / (p.y_hi() - p.y_lo()) * p.height());
  return static_cast<std::size_t>(j) * p.width() + i;
}

// A map whose every pixel holds its own index.
std::vector<double> index_map(int64_t nside) {
  std::vector<double> m(12 * static_cast<std::size_t>(nside) * nside);
  for (std::size_t p = 0; p < m.size(); ++p) m[p] = static_cast<double>(p);
  return m;
}

TEST(Rasterize, ACellAtAKnownLongitudeLatitudeShowsThePixelThatHoldsIt) {
  const int64_t nside = 16;
  const Healpix_Base2 hp(nside, RING, SET_NSIDE);
  const auto map = index_map(nside);
  for (const auto& p : {MapProjection::mollweide(30 * rad, 800),
                        MapProjection::lonlat_box(-40 * rad, 40 * rad, -30 * rad, 50 * rad, 800)}) {
    const MapRaster r = rasterize(map, p, false);
    ASSERT_EQ(r.nside_drawn, nside);  // pixels larger than cells: looked up directly
    for (double lon : {-35.0, -10.0, 0.0, 20.0, 38.0})
      for (double lat : {-25.0, 0.0, 17.0, 45.0}) {
        // The centre of the pixel at (lon, lat), so that the cell around it is well inside the pixel.
        const int64_t pix = hp.ang2pix(pointing(pi / 2 - lat * rad, std::fmod(lon * rad + 2 * pi, 2 * pi)));
        const pointing c = hp.pix2ang(pix);
        double x = 0, y = 0;
        p.sky_to_plane(c.phi, pi / 2 - c.theta, x, y);
        const std::size_t cell = cell_at(p, x, y);
        ASSERT_EQ(r.kind[cell], CellKind::value);
        EXPECT_EQ(r.value[cell], static_cast<float>(pix)) << lon << ", " << lat;
      }
  }
}

TEST(Rasterize, AFullSkyMapOfAKnownFunctionRoundTrips) {
  const int64_t nside = 64;
  const Healpix_Base2 hp(nside, RING, SET_NSIDE);
  auto f = [](double theta, double phi) { return std::cos(theta) + 0.5 * std::sin(theta) * std::cos(phi); };
  std::vector<double> map(static_cast<std::size_t>(hp.Npix()));
  for (int64_t p = 0; p < hp.Npix(); ++p) {
    const pointing a = hp.pix2ang(p);
    map[static_cast<std::size_t>(p)] = f(a.theta, a.phi);
  }
  const auto proj = MapProjection::mollweide(0, 800);
  const MapRaster r = rasterize(map, proj, false);
  ASSERT_EQ(r.nside_drawn, nside);  // pixels of about four cells: looked up directly
  std::size_t inside = 0;
  for (int j = 0; j < r.height; ++j)
    for (int i = 0; i < r.width; ++i) {
      const auto d = proj.cell_direction(i, j);
      const std::size_t c = static_cast<std::size_t>(j) * r.width + i;
      if (!d) {
        EXPECT_EQ(r.kind[c], CellKind::outside);
        continue;
      }
      ++inside;
      ASSERT_EQ(r.kind[c], CellKind::value) << i << ", " << j;
      // Within a pixel (about 0.9° at nside 64) of the cell's own direction; |∇f| ≤ 1.2.
      EXPECT_NEAR(r.value[c], f(d->theta, d->phi), 0.03) << i << ", " << j;
    }
  EXPECT_NEAR(static_cast<double>(inside) / (r.width * r.height), pi / 4, 0.01);
  EXPECT_NEAR(r.value_min, -std::sqrt(1.25), 0.03);  // f's extremes, ±√(1 + 1/4)
  EXPECT_NEAR(r.value_max, std::sqrt(1.25), 0.03);
}

// Number of 8-connected groups of value cells.
int value_components(const MapRaster& r) {
  std::vector<int> label(r.kind.size(), 0);
  int groups = 0;
  for (std::size_t start = 0; start < r.kind.size(); ++start) {
    if (r.kind[start] != CellKind::value || label[start]) continue;
    ++groups;
    std::vector<std::size_t> stack{start};
    label[start] = groups;
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(c % r.width), j = static_cast<int>(c / r.width);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || nj < 0 || ni >= r.width || nj >= r.height) continue;
          const std::size_t n = static_cast<std::size_t>(nj) * r.width + ni;
          if (r.kind[n] == CellKind::value && !label[n]) label[n] = groups, stack.push_back(n);
        }
    }
  }
  return groups;
}

// Only the pixels a circle of radius_deg around (lon 30°, lat 20°) passes
// through are observed: a chain one pixel wide, as a scan's circle leaves.
std::vector<double> ring_map(int64_t nside, double radius_deg) {
  const Healpix_Base2 hp(nside, RING, SET_NSIDE);
  std::vector<double> map(static_cast<std::size_t>(hp.Npix()), healpix_unseen);
  const vec3 centre = pointing(70 * rad, 30 * rad).to_vec3();
  const vec3 east = crossprod(vec3(0, 0, 1), centre).Norm(), north = crossprod(centre, east);
  const double r = radius_deg * rad;
  for (int k = 0; k < 200000; ++k) {
    const double a = 2 * pi * k / 200000;
    const vec3 v = centre * std::cos(r) + (east * std::cos(a) + north * std::sin(a)) * std::sin(r);
    map[static_cast<std::size_t>(hp.vec2pix(v))] = 1 + k % 7;
  }
  return map;
}

TEST(Rasterize, ARingOfObservedPixelsAtHighNsideIsAConnectedRingOfCells) {
  const auto map = ring_map(512, 25);  // pixels of 0.11°, cells of 0.45°
  const auto proj = MapProjection::mollweide(0, 800);
  const MapRaster r = rasterize(map, proj, false);
  EXPECT_LT(r.nside_drawn, 512);
  std::size_t coloured = 0;
  for (CellKind k : r.kind) coloured += k == CellKind::value;
  // At least one cell per cell width along the 2π × 25° circumference.
  EXPECT_GT(static_cast<double>(coloured), 2 * pi * 25 / 0.45);
  EXPECT_EQ(value_components(r), 1);
}

TEST(Rasterize, ARingOfObservedPixelsOnAPatchIsAConnectedRingOfCells) {
  const auto map = ring_map(512, 10);
  const auto proj = choose_projection(map, 800, false);
  ASSERT_FALSE(proj.full_sky());
  const MapRaster r = rasterize(map, proj, false);
  EXPECT_EQ(value_components(r), 1);
}

TEST(Rasterize, UnseenAndNanPixelsAreGreyCellsInsideTheProjection) {
  const int64_t nside = 32;
  const Healpix_Base2 hp(nside, RING, SET_NSIDE);
  std::vector<double> map(static_cast<std::size_t>(hp.Npix()), 1.0);
  for (int64_t p = 0; p < hp.Npix(); ++p) {
    const pointing a = hp.pix2ang(p);
    if (a.theta < pi / 3) map[static_cast<std::size_t>(p)] = healpix_unseen;  // north of +30°
    if (a.theta > 2 * pi / 3) map[static_cast<std::size_t>(p)] = NAN;         // south of −30°
  }
  const auto proj = MapProjection::mollweide(0, 400);
  const MapRaster r = rasterize(map, proj, false);
  double x = 0, y = 0;
  for (double lat : {60.0, -60.0}) {
    proj.sky_to_plane(0, lat * rad, x, y);
    const std::size_t c = cell_at(proj, x, y);
    EXPECT_EQ(r.kind[c], CellKind::unseen) << lat;
    EXPECT_TRUE(std::isnan(r.value[c]));
  }
  proj.sky_to_plane(0, 0, x, y);
  EXPECT_EQ(r.kind[cell_at(proj, x, y)], CellKind::value);
  EXPECT_EQ(r.kind[0], CellKind::outside);
}

TEST(Rasterize, NonPositiveValuesAreUnseenOnALogScale) {
  std::vector<double> map(12, 5.0);
  map[0] = 0;
  EXPECT_FALSE(observed_value(map[0], true));
  EXPECT_TRUE(observed_value(map[0], false));
  EXPECT_FALSE(observed_value(healpix_unseen, false));
}

TEST(Rasterize, RejectsAMapThatIsNotAHealpixSize) {
  EXPECT_THROW(rasterize(std::vector<double>(13, 0.0), MapProjection::mollweide(0, 100), false),
               std::invalid_argument);
}

}  // namespace
}  // namespace mm::plots
