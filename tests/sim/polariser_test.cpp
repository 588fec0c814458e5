// Polariser schedules: the angle rules, their names, and how the grid scan
// applies them.
#include "sim/polariser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/grid_scan.hpp"

namespace mm::sim {
namespace {

constexpr double kDeg45 = std::numbers::pi / 4;

// φ_b − φ_a reduced to [0, π): polarisation angles are defined modulo 180°.
double advance_mod_pi(double a, double b) {
  const double d = std::fmod(b - a, std::numbers::pi);
  return d < 0 ? d + std::numbers::pi : d;
}

// A small grid (4 passes × 6 lines × 25 samples) for the schedule tests.
GridScanParams small_grid() {
  return {.nside = 64,
          .patch_deg = 5.0,
          .center_lon_deg = 30.0,
          .center_lat_deg = -20.0,
          .lines = 6,
          .passes = 4,
          .sample_rate_hz = 5.0,
          .scan_speed_deg_s = 1.0};
}

TEST(Polariser, FastAdvances45DegreesEverySample) {
  for (std::size_t t = 0; t < 12; ++t)
    EXPECT_DOUBLE_EQ(polariser_angle(Polariser::fast, t, 7, 2), kDeg45 * static_cast<double>(t % 4)) << "t = " << t;
  // Only the sample index matters.
  EXPECT_EQ(polariser_angle(Polariser::fast, 5, 0, 0), polariser_angle(Polariser::fast, 5, 99, 3));
}

TEST(Polariser, MediumAdvances45DegreesEverySegment) {
  for (std::size_t seg = 0; seg < 12; ++seg)
    EXPECT_DOUBLE_EQ(polariser_angle(Polariser::medium, 1000 + seg, seg, 0), kDeg45 * static_cast<double>(seg % 4));
  EXPECT_EQ(polariser_angle(Polariser::medium, 0, 6, 0), polariser_angle(Polariser::medium, 12345, 6, 3));
}

TEST(Polariser, SlowAdvances45DegreesEveryRepetition) {
  for (int rep = 0; rep < 4; ++rep) EXPECT_DOUBLE_EQ(polariser_angle(Polariser::slow, 17, 3, rep), kDeg45 * rep);
  EXPECT_EQ(polariser_angle(Polariser::slow, 0, 0, 2), polariser_angle(Polariser::slow, 999, 55, 2));
}

TEST(Polariser, NoneIsAlwaysZero) {
  for (std::size_t t = 0; t < 8; ++t)
    EXPECT_EQ(polariser_angle(Polariser::none, t, t / 2, static_cast<int>(t % 4)), 0.0);
}

TEST(Polariser, OnlySlowRepeatsTheScan) {
  EXPECT_EQ(scan_repetitions(Polariser::slow), 4);
  EXPECT_EQ(scan_repetitions(Polariser::fast), 1);
  EXPECT_EQ(scan_repetitions(Polariser::medium), 1);
  EXPECT_EQ(scan_repetitions(Polariser::none), 1);
}

TEST(Polariser, NamesRoundTripAndBadNamesAreRejectedWithTheAcceptedList) {
  for (Polariser p : {Polariser::fast, Polariser::medium, Polariser::slow, Polariser::none})
    EXPECT_EQ(polariser_from_string(to_string(p)), p);
  EXPECT_EQ(to_string(Polariser::medium), "medium");
  for (const char* bad : {"", "Fast", "medium ", "bj2", "slowest"}) {
    try {
      polariser_from_string(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      for (const char* name : {"fast", "medium", "slow", "none"}) EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
}

TEST(Polariser, FastOnTheGridFollowsTheWholeScanSampleIndex) {
  const Scan scan = grid_scan(small_grid(), Polariser::fast);
  ASSERT_EQ(scan.psi_rad.size(), scan.n_samples());
  for (std::size_t t = 0; t < scan.n_samples(); ++t)
    ASSERT_DOUBLE_EQ(scan.psi_rad[t], kDeg45 * static_cast<double>(t % 4)) << "t = " << t;
}

TEST(Polariser, MediumOnTheGridIsConstantAlongALineAndTurns45DegreesBetweenLines) {
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::medium);
  const std::size_t per_line = samples_per_line(p);
  const std::size_t n_lines = static_cast<std::size_t>(p.passes) * static_cast<std::size_t>(p.lines);
  ASSERT_EQ(scan.n_samples(), n_lines * per_line);
  for (std::size_t line = 0; line < n_lines; ++line) {
    const double first = scan.psi_rad[line * per_line];
    for (std::size_t i = 1; i < per_line; ++i) ASSERT_EQ(scan.psi_rad[line * per_line + i], first) << "line " << line;
    if (line + 1 < n_lines) {  // across passes too: every line reverses or turns the scan
      EXPECT_NEAR(advance_mod_pi(first, scan.psi_rad[(line + 1) * per_line]), kDeg45, 1e-12) << "line " << line;
    }
  }
}

TEST(Polariser, SlowOnTheGridRepeatsTheScanFourTimesTurning45DegreesEachTime) {
  const GridScanParams p = small_grid();
  const Scan once = grid_scan(p, Polariser::none);
  const Scan scan = grid_scan(p, Polariser::slow);
  const std::size_t n = once.n_samples();
  ASSERT_EQ(scan.n_samples(), 4 * n);
  for (std::size_t rep = 0; rep < 4; ++rep) {
    const std::vector<int64_t> pixels(scan.pixels.begin() + static_cast<std::ptrdiff_t>(rep * n),
                                      scan.pixels.begin() + static_cast<std::ptrdiff_t>((rep + 1) * n));
    EXPECT_EQ(pixels, once.pixels) << "repetition " << rep;
    const double angle = scan.psi_rad[rep * n];
    EXPECT_NEAR(angle, kDeg45 * static_cast<double>(rep), 1e-12);
    for (std::size_t t = rep * n; t < (rep + 1) * n; ++t) ASSERT_EQ(scan.psi_rad[t], angle) << "t = " << t;
  }
}

TEST(Polariser, NoneOnTheGridGivesZeroAngles) {
  const Scan scan = grid_scan(small_grid(), Polariser::none);
  for (double psi : scan.psi_rad) ASSERT_EQ(psi, 0.0);
}

}  // namespace
}  // namespace mm::sim
