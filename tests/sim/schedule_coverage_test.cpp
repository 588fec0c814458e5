// Every polariser schedule on every scan geometry sees each observed pixel at
// enough angles to solve for I, Q and U: at most 0.1 % of the pixels fall below
// the default rcond threshold, including the line counts and samples per
// revolution that are multiples of 4, where the paper's literal counters alias
// (docs/method.md, "Polariser schedules").
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"
#include "solver/block_diagonal.hpp"
#include "solver/fft_plans.hpp"
#include "solver/inverse_noise.hpp"
#include "solver/pointing.hpp"

namespace mm::sim {
namespace {

constexpr double kRcondThreshold = 1e-3;  // the solver's default (solver.rcond_threshold)

struct Coverage {
  std::size_t observed = 0, excluded = 0;
  double excluded_share() const { return static_cast<double>(excluded) / static_cast<double>(observed); }
};

// The excluded pixels under white noise, as the solver decides them.
Coverage coverage(const Scan& scan) {
  const auto n_sky = static_cast<int64_t>(12) * scan.nside * scan.nside;
  const Pointing pointing = Pointing::build(scan.pixels, scan.psi_rad, 3, n_sky);
  FftPlanCache plans;
  const InverseNoise white({0, scan.n_samples()}, {{1.0}}, plans);
  const PixelBlocks blocks = PixelBlocks::accumulate(pointing, white);
  const std::vector<char> drop = ill_conditioned_pixels(blocks, kRcondThreshold);
  Coverage c;
  for (std::size_t p = 0; p < blocks.n_pixels(); ++p) {
    if (blocks.hits[p] == 0) continue;
    ++c.observed;
    c.excluded += drop[p] ? 1 : 0;
  }
  return c;
}

constexpr Polariser kSchedules[] = {Polariser::fast, Polariser::medium, Polariser::slow};

TEST(ScheduleCoverage, GridLinesOfEveryResidueMod4LoseAtMostATenthOfAPercent) {
  for (int lines : {24, 25, 26, 27, 128, 129})
    for (double speed : {1.0, 10.0}) {  // 20 and 2 samples per 1° (10 and 1 per pixel at nside 64)
      GridScanParams p = GridScanParams{};
      p.nside = 64;
      p.patch_deg = 10.0;
      p.lines = lines;
      p.passes = 8;
      p.sample_rate_hz = 20.0;
      p.scan_speed_deg_s = speed;
      for (Polariser pol : kSchedules) {
        const Coverage c = coverage(grid_scan(p, pol));
        EXPECT_LE(c.excluded_share(), 1e-3) << to_string(pol) << ", " << lines << " lines at " << speed << "°/s: "
                                            << c.excluded << " of " << c.observed << " pixels excluded";
      }
    }
}

TEST(ScheduleCoverage, CirclesOfEveryResidueMod4LoseAtMostATenthOfAPercent) {
  for (bool big : {false, true})
    for (std::size_t spr : {470u, 940u, 1880u, 1881u, 1882u, 1883u, 2048u}) {
      CircleScanParams p = big ? CircleScanParams::big_circles() : CircleScanParams::small_circles();
      p.nside = 128;
      p.circles = big ? 16 : 32;
      p.revolutions = 4;
      p.samples_per_revolution = spr;
      for (Polariser pol : kSchedules) {
        const Coverage c = coverage(circle_scan(p, pol));
        EXPECT_LE(c.excluded_share(), 1e-3) << to_string(pol) << (big ? ", big" : ", small") << " circles, " << spr
                                            << " samples per revolution: " << c.excluded << " of " << c.observed
                                            << " pixels excluded";
      }
    }
}

}  // namespace
}  // namespace mm::sim
