// Grid scan (paper case 1): sizes, pixels inside the patch, the row/column
// geometry, the boustrophedon, and the paper's pixel and sample counts.
#include "sim/grid_scan.hpp"

#include <gtest/gtest.h>
#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/pointing.h>
#include <healpix_cxx/vec3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <vector>

namespace mm::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct LonLat {
  double lon_deg, lat_deg;  // lon in (−180°, 180°]
};

LonLat lon_lat(const Healpix_Base& hp, int64_t pixel) {
  const pointing a = hp.pix2ang(static_cast<int>(pixel));
  double lon = a.phi / kDeg;
  if (lon > 180) lon -= 360;
  return {lon, 90 - a.theta / kDeg};
}

// Side of a pixel, √(4π / Npix), degrees.
double pixel_size_deg(int nside) { return std::sqrt(4 * std::numbers::pi / (12.0 * nside * nside)) / kDeg; }

double distance_deg(const Healpix_Base& hp, int64_t a, int64_t b) {
  const vec3 va = hp.pix2vec(static_cast<int>(a)), vb = hp.pix2vec(static_cast<int>(b));
  return std::acos(std::clamp(dotprod(va, vb), -1.0, 1.0)) / kDeg;
}

std::size_t distinct_pixels(const Scan& scan) {
  return std::set<int64_t>(scan.pixels.begin(), scan.pixels.end()).size();
}

// A small grid for the geometric tests: 6° patch at nside 128 (pixels of 0.46°),
// 4 passes × 24 lines 0.25° apart, 120 samples per line.
GridScanParams small_grid() {
  return {.nside = 128,
          .patch_deg = 6.0,
          .center_lon_deg = 0.0,
          .center_lat_deg = 15.0,
          .lines = 24,
          .passes = 4,
          .sample_rate_hz = 20.0,
          .scan_speed_deg_s = 1.0};
}

// The paper's defaults, built once (1.02e6 samples).
const Scan& default_scan() {
  static const Scan scan = grid_scan(GridScanParams{}, Polariser::medium);
  return scan;
}

TEST(GridScan, SamplesPerLineIsPatchOverStepRoundedAndAtLeastOne) {
  GridScanParams p;
  EXPECT_EQ(samples_per_line(p), 1000u);  // 20° at 1°/s and 50 Hz
  p.patch_deg = 10.0;
  p.scan_speed_deg_s = 2.0;
  p.sample_rate_hz = 10.0;
  EXPECT_EQ(samples_per_line(p), 50u);
  p.patch_deg = 10.09;  // 50.45 steps
  EXPECT_EQ(samples_per_line(p), 50u);
  p.patch_deg = 10.11;  // 50.55 steps
  EXPECT_EQ(samples_per_line(p), 51u);
  p.patch_deg = 0.01;
  EXPECT_EQ(samples_per_line(p), 1u);
}

TEST(GridScan, SampleCountIsPassesTimesLinesTimesSamplesPerLineAndFourTimesForSlow) {
  const GridScanParams p = small_grid();
  const std::size_t expected = static_cast<std::size_t>(p.passes * p.lines) * samples_per_line(p);
  for (Polariser pol : {Polariser::fast, Polariser::medium, Polariser::none, Polariser::slow}) {
    const std::size_t reps = pol == Polariser::slow ? 4 : 1;
    const Scan scan = grid_scan(p, pol);
    EXPECT_EQ(scan.n_samples(), reps * expected) << to_string(pol);
    EXPECT_EQ(scan.psi_rad.size(), scan.n_samples()) << to_string(pol);
    EXPECT_EQ(grid_scan_size(p, pol).samples, scan.n_samples()) << to_string(pol);
  }
}

TEST(GridScan, OneStationaryIntervalCoversAllSamples) {
  const Scan scan = grid_scan(small_grid(), Polariser::slow);
  EXPECT_EQ(scan.n_intervals(), 1u);
  EXPECT_EQ(scan.interval_begin, (std::vector<std::size_t>{0, scan.n_samples()}));
  EXPECT_EQ(grid_scan_size(small_grid(), Polariser::slow).intervals, 1u);
}

TEST(GridScan, PixelsAreValidRingIndicesAndHitsSumToTheSampleCount) {
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::fast);
  EXPECT_EQ(scan.nside, p.nside);
  const auto npix = static_cast<int64_t>(12) * p.nside * p.nside;
  std::vector<std::size_t> hits(static_cast<std::size_t>(npix), 0);
  for (int64_t pix : scan.pixels) {
    ASSERT_GE(pix, 0);
    ASSERT_LT(pix, npix);
    ++hits[static_cast<std::size_t>(pix)];
  }
  std::size_t total = 0, seen = 0;
  for (std::size_t h : hits) {
    total += h;
    seen += h > 0;
  }
  EXPECT_EQ(total, scan.n_samples());
  EXPECT_EQ(seen, distinct_pixels(scan));
}

TEST(GridScan, PixelsLieInsideThePatchAndReachItsEdges) {
  // At nside 128 (pixels of 0.46°, coarser than the 0.25° line spacing) and 2048
  // (pixels of 0.03°, which resolve where the outer lines run).
  for (int nside : {128, 2048}) {
    GridScanParams p = small_grid();
    p.nside = nside;
    const Scan scan = grid_scan(p, Polariser::none);
    const Healpix_Base hp(p.nside, RING, SET_NSIDE);
    const double half = p.patch_deg / 2;
    // A pixel centre lies within max_pixrad (≈ 1.04 pixel sizes) of any point of
    // the pixel; in longitude that angle is stretched by 1 / cos(lat) at the patch
    // edge farthest from the equator.
    const double margin_lat = hp.max_pixrad() / kDeg;
    const double stretch = 1 / std::cos((std::abs(p.center_lat_deg) + half + margin_lat) * kDeg);
    const double margin_lon = margin_lat * stretch;
    EXPECT_LT(margin_lat, 1.1 * pixel_size_deg(p.nside));
    // The outermost samples run half a line spacing (or half a step) inside the edge.
    const double inset = std::max(p.patch_deg / p.lines, p.scan_speed_deg_s / p.sample_rate_hz) / 2;
    double lon_min = 1e9, lon_max = -1e9, lat_min = 1e9, lat_max = -1e9;
    for (int64_t pix : scan.pixels) {
      const LonLat a = lon_lat(hp, pix);
      lon_min = std::min(lon_min, a.lon_deg);
      lon_max = std::max(lon_max, a.lon_deg);
      lat_min = std::min(lat_min, a.lat_deg);
      lat_max = std::max(lat_max, a.lat_deg);
    }
    EXPECT_GE(lon_min, p.center_lon_deg - half - margin_lon) << "nside " << nside;
    EXPECT_LE(lon_max, p.center_lon_deg + half + margin_lon) << "nside " << nside;
    EXPECT_GE(lat_min, p.center_lat_deg - half - margin_lat) << "nside " << nside;
    EXPECT_LE(lat_max, p.center_lat_deg + half + margin_lat) << "nside " << nside;
    EXPECT_LE(lon_min, p.center_lon_deg - half + inset + margin_lon) << "nside " << nside;
    EXPECT_GE(lon_max, p.center_lon_deg + half - inset - margin_lon) << "nside " << nside;
    EXPECT_LE(lat_min, p.center_lat_deg - half + inset + margin_lat) << "nside " << nside;
    EXPECT_GE(lat_max, p.center_lat_deg + half - inset - margin_lat) << "nside " << nside;
  }
}

TEST(GridScan, EveryPixelInsideThePatchIsObserved) {
  // Lines are closer than a pixel, so every pixel whose centre lies inside the
  // patch shrunk by max_pixrad is observed: no holes.
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::none);
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const double half = p.patch_deg / 2;
  const double margin_lat = hp.max_pixrad() / kDeg;
  const double margin_lon = margin_lat / std::cos((std::abs(p.center_lat_deg) + half) * kDeg);
  const std::set<int64_t> seen(scan.pixels.begin(), scan.pixels.end());
  int inner = 0;
  for (int pix = 0; pix < hp.Npix(); ++pix) {
    const LonLat a = lon_lat(hp, pix);
    if (std::abs(a.lon_deg - p.center_lon_deg) < half - margin_lon &&
        std::abs(a.lat_deg - p.center_lat_deg) < half - margin_lat) {
      ++inner;
      EXPECT_TRUE(seen.contains(pix)) << "pixel " << pix << " at lon " << a.lon_deg << ", lat " << a.lat_deg;
    }
  }
  EXPECT_GT(inner, 100);
}

TEST(GridScan, RowsVaryLongitudeAtFixedLatitudeAndColumnsTheReverse) {
  // Pass 0 runs along rows, pass 1 along columns. Along a line the pixel centres
  // wander across the line by less than a pixel (HEALPix centres near the line
  // sit in two adjacent rings, or at two adjacent longitudes).
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::none);
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const std::size_t per_line = samples_per_line(p);
  const double size = pixel_size_deg(p.nside);
  auto spread = [&](std::size_t line) {
    double lon_lo = 1e9, lon_hi = -1e9, lat_lo = 1e9, lat_hi = -1e9;
    for (std::size_t t = line * per_line; t < (line + 1) * per_line; ++t) {
      const LonLat a = lon_lat(hp, scan.pixels[t]);
      lon_lo = std::min(lon_lo, a.lon_deg);
      lon_hi = std::max(lon_hi, a.lon_deg);
      lat_lo = std::min(lat_lo, a.lat_deg);
      lat_hi = std::max(lat_hi, a.lat_deg);
    }
    return LonLat{lon_hi - lon_lo, lat_hi - lat_lo};
  };
  for (std::size_t line : {std::size_t{0}, std::size_t{5}, static_cast<std::size_t>(p.lines - 1)}) {
    const LonLat row = spread(line);
    EXPECT_LT(row.lat_deg, size) << "row " << line;
    EXPECT_NEAR(row.lon_deg, p.patch_deg, 2 * size / std::cos((p.center_lat_deg + p.patch_deg / 2) * kDeg))
        << "row " << line;
    const LonLat column = spread(static_cast<std::size_t>(p.lines) + line);
    EXPECT_LT(column.lon_deg, size) << "column " << line;
    EXPECT_NEAR(column.lat_deg, p.patch_deg, 2 * size) << "column " << line;
  }
}

TEST(GridScan, LinesRunBackAndForthWithSmallSteps) {
  // Consecutive samples of a line stay in the same or a neighbouring pixel, and the
  // next line starts where the previous one ended (boustrophedon), at most one line
  // spacing away, except at a change of pass (rows → columns).
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::none);
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const std::size_t per_line = samples_per_line(p);
  const double step = p.scan_speed_deg_s / p.sample_rate_hz;
  const double spacing = p.patch_deg / p.lines;
  const double pixrad = hp.max_pixrad() / kDeg;
  for (std::size_t t = 0; t + 1 < scan.n_samples(); ++t) {
    const std::size_t line = t / per_line;
    if ((t + 1) % per_line != 0) {
      ASSERT_LT(distance_deg(hp, scan.pixels[t], scan.pixels[t + 1]), step + 2 * pixrad) << "t = " << t;
    } else if ((line + 1) % static_cast<std::size_t>(p.lines) != 0) {
      ASSERT_LT(distance_deg(hp, scan.pixels[t], scan.pixels[t + 1]), spacing + 2 * pixrad) << "line " << line;
    }
  }
  // The first line's two ends are a patch apart.
  EXPECT_GT(distance_deg(hp, scan.pixels[0], scan.pixels[per_line - 1]), 0.8 * p.patch_deg);
}

TEST(GridScan, SizeEstimateMatchesTheScan) {
  // The estimate is the patch's solid angle in pixels; the scan also sees the
  // pixels its edges cut, a fraction ~ 2 pixels / patch side, so patches tens of
  // pixels across (44 here, 87 for the defaults) are within 10 %, and never below.
  // At latitudes 40°–60° the solid angle is 0.64 of the flat lon × lat area.
  for (const GridScanParams& p :
       {GridScanParams{.nside = 128, .patch_deg = 20.0, .center_lat_deg = 50.0}, GridScanParams{}}) {
    const ScanSize size = grid_scan_size(p, Polariser::medium);
    const Scan scan = p.nside == 256 ? default_scan() : grid_scan(p, Polariser::medium);
    EXPECT_EQ(size.samples, scan.n_samples());
    const auto distinct = static_cast<double>(distinct_pixels(scan));
    EXPECT_NEAR(static_cast<double>(size.pixels_estimate), distinct, 0.10 * distinct) << "nside " << p.nside;
    EXPECT_LE(static_cast<double>(size.pixels_estimate), distinct) << "nside " << p.nside;
  }
}

TEST(GridScan, DefaultsGiveThePapersCaseOneSizes) {
  const GridScanParams p;
  const Scan& scan = default_scan();
  const std::size_t distinct = distinct_pixels(scan);
  std::printf("[ info     ] default grid at nside %d: %zu distinct pixels (paper 7762), %zu samples, estimate %zu\n",
              p.nside, distinct, scan.n_samples(), grid_scan_size(p, Polariser::medium).pixels_estimate);
  EXPECT_NEAR(static_cast<double>(distinct), 7762.0, 0.10 * 7762);
  EXPECT_NEAR(static_cast<double>(scan.n_samples()), 1.0e6, 0.05e6);
  EXPECT_EQ(scan.n_samples(), 8u * 128u * 1000u);
  EXPECT_NEAR(static_cast<double>(grid_scan_size(p, Polariser::medium).pixels_estimate), static_cast<double>(distinct),
              0.10 * static_cast<double>(distinct));
  EXPECT_EQ(scan.n_intervals(), 1u);
}

}  // namespace
}  // namespace mm::sim
