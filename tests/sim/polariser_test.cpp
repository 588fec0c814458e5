// Polariser schedules: the angle rules, their names, and how the grid scan
// applies them.
#include "sim/polariser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/circle_scan.hpp"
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

TrackPosition at(std::size_t along, std::size_t first_segment, std::size_t retrace, int repetition = 0) {
  return {.along = along, .first_segment = first_segment, .retrace = retrace, .repetition = repetition};
}

TEST(Polariser, FastAdvances45DegreesEverySampleAndEachRetraceStartsOneStepOn) {
  for (std::size_t t = 0; t < 12; ++t)
    EXPECT_DOUBLE_EQ(polariser_angle(Polariser::fast, at(t, 7, 0)), kDeg45 * static_cast<double>(t % 4)) << "t = " << t;
  // The same place on the track in four traces: four different angles.
  for (std::size_t r = 0; r < 4; ++r)
    EXPECT_DOUBLE_EQ(polariser_angle(Polariser::fast, at(10, 3, r)), kDeg45 * static_cast<double>((10 + r) % 4));
  EXPECT_EQ(polariser_angle(Polariser::fast, at(5, 0, 1, 0)), polariser_angle(Polariser::fast, at(5, 99, 1, 3)));
}

TEST(Polariser, MediumAdvances45DegreesEverySegmentAndEachRetraceStartsOneStepOn) {
  for (std::size_t seg = 0; seg < 12; ++seg)
    EXPECT_DOUBLE_EQ(polariser_angle(Polariser::medium, at(1000, seg, 0)), kDeg45 * static_cast<double>(seg % 4));
  for (std::size_t r = 0; r < 4; ++r)
    EXPECT_DOUBLE_EQ(polariser_angle(Polariser::medium, at(0, 6, r)), kDeg45 * static_cast<double>((6 + r) % 4));
  EXPECT_EQ(polariser_angle(Polariser::medium, at(0, 6, 1)), polariser_angle(Polariser::medium, at(12345, 6, 1, 3)));
}

TEST(Polariser, SlowAdvances45DegreesEveryRepetition) {
  for (int rep = 0; rep < 4; ++rep) EXPECT_DOUBLE_EQ(polariser_angle(Polariser::slow, at(17, 3, 2, rep)), kDeg45 * rep);
  EXPECT_EQ(polariser_angle(Polariser::slow, at(0, 0, 0, 2)), polariser_angle(Polariser::slow, at(999, 55, 7, 2)));
}

TEST(Polariser, NoneIsAlwaysZero) {
  for (std::size_t t = 0; t < 8; ++t)
    EXPECT_EQ(polariser_angle(Polariser::none, at(t, t / 2, t / 3, static_cast<int>(t % 4))), 0.0);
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

// The grid's samples line by line: line j of the whole scan is [j·per_line, (j+1)·per_line).
struct GridLines {
  std::size_t per_line, lines, passes;
  std::size_t begin(std::size_t pass, std::size_t line) const { return (pass * lines + line) * per_line; }
};

GridLines lines_of(const GridScanParams& p) {
  return {samples_per_line(p), static_cast<std::size_t>(p.lines), static_cast<std::size_t>(p.passes)};
}

TEST(Polariser, FastOnTheGridSteps45DegreesPerSampleAndEachRetracedLineStartsOneStepOn) {
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::fast);
  const GridLines g = lines_of(p);
  ASSERT_EQ(scan.n_samples(), g.passes * g.lines * g.per_line);
  for (std::size_t pass = 0; pass < g.passes; ++pass)
    for (std::size_t line = 0; line < g.lines; ++line) {
      const std::size_t b = g.begin(pass, line);
      for (std::size_t i = 0; i < g.per_line; ++i)
        ASSERT_NEAR(advance_mod_pi(scan.psi_rad[b], scan.psi_rad[b + i]), kDeg45 * static_cast<double>(i % 4), 1e-12)
            << "pass " << pass << " line " << line << " sample " << i;
      if (pass >= 2) {  // pass − 2 traced the same line, in the same direction, one step behind
        ASSERT_EQ(scan.pixels[b], scan.pixels[g.begin(pass - 2, line)]);
        EXPECT_NEAR(advance_mod_pi(scan.psi_rad[g.begin(pass - 2, line)], scan.psi_rad[b]), kDeg45, 1e-12)
            << "pass " << pass << " line " << line;
      }
    }
}

TEST(Polariser, MediumOnTheGridIsConstantAlongALineTurns45DegreesBetweenLinesAndMovesOnWhenALineIsRetraced) {
  const GridScanParams p = small_grid();
  const Scan scan = grid_scan(p, Polariser::medium);
  const GridLines g = lines_of(p);
  ASSERT_EQ(scan.n_samples(), g.passes * g.lines * g.per_line);
  for (std::size_t pass = 0; pass < g.passes; ++pass)
    for (std::size_t line = 0; line < g.lines; ++line) {
      const std::size_t b = g.begin(pass, line);
      for (std::size_t i = 1; i < g.per_line; ++i) ASSERT_EQ(scan.psi_rad[b + i], scan.psi_rad[b]) << "line " << line;
      if (line + 1 < g.lines) {
        EXPECT_NEAR(advance_mod_pi(scan.psi_rad[b], scan.psi_rad[g.begin(pass, line + 1)]), kDeg45, 1e-12)
            << "pass " << pass << " line " << line;
      }
      if (pass >= 2) {
        EXPECT_NEAR(advance_mod_pi(scan.psi_rad[g.begin(pass - 2, line)], scan.psi_rad[b]), kDeg45, 1e-12)
            << "pass " << pass << " line " << line;
      }
    }
}

TEST(Polariser, OnACircleEachRevolutionSeesEveryPlaceOneStepOnForAnySamplesPerRevolution) {
  for (std::size_t spr : {400u, 401u, 402u, 403u}) {  // every residue mod 4
    CircleScanParams p = CircleScanParams::small_circles();
    p.circles = 2;
    p.revolutions = 4;
    p.samples_per_revolution = spr;
    for (Polariser pol : {Polariser::fast, Polariser::medium}) {
      const Scan scan = circle_scan(p, pol);
      for (std::size_t c = 0; c < 2; ++c)
        for (std::size_t r = 1; r < 4; ++r)
          for (std::size_t k : {std::size_t{0}, std::size_t{1}, spr / 2, spr - 1}) {
            const std::size_t now = (c * 4 + r) * spr + k, before = now - spr;
            ASSERT_EQ(scan.pixels[now], scan.pixels[before]);
            EXPECT_NEAR(advance_mod_pi(scan.psi_rad[before], scan.psi_rad[now]), kDeg45, 1e-12)
                << to_string(pol) << ", " << spr << " samples per revolution, circle " << c << " revolution " << r;
          }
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
