#include "experiments/run/memory_estimate.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "experiments/run/memory_guard.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "solver/pixel_runs.hpp"

namespace mm::exp {
namespace {

ExperimentSpec parse(const std::string& text) {
  return parse_experiment(YAML::Load(text), "t.yaml", MAPMAKER_SOURCE_ROOT);
}

MemoryEstimate estimate(const std::string& extra) {
  const auto s = parse("name: x\nsky: {enabled: false}\n" + extra);
  return estimate_memory(s.runs[0], s.output);
}

TEST(MemoryEstimate, CountsMonteCarloRightHandSides) {
  const auto one = estimate(""), ten = estimate("noise: {realisations: 10}\n"),
             many = estimate("noise: {realisations: 1000}\n");
  // Each realisation's binned Pᵀ diag(N⁻¹) d, and nine more b: pixel vectors of I Q U doubles.
  const double vec = 3 * 8 * 1.1 * static_cast<double>(ten.size.pixels_estimate);
  EXPECT_NEAR(one.rhs_bytes, 1 * vec, 1.0);
  EXPECT_NEAR(ten.rhs_bytes, (9 + 10) * vec, 1.0);
  // Ten fit beside the noise generation's peak; a thousand set the run's,
  // made while the TOD is still held (8 B a sample).
  const double n = static_cast<double>(many.size.samples);
  EXPECT_NEAR(many.peak_bytes, many.process_bytes + 8 * n + many.solver_bytes + many.rhs_bytes, 1.0);
  EXPECT_GT(many.peak_bytes, one.peak_bytes);
}

TEST(MemoryEstimate, CountsKrylovBasesAndTheCoarseSpace) {
  const auto bd = estimate("");
  EXPECT_EQ(bd.krylov_bytes, 0.0);
  EXPECT_EQ(bd.coarse_bytes, 0.0);
  const auto post = estimate("solver: {preconditioner: two_level, coarse_space: a_posteriori, krylov_steps: 400}\n");
  const auto post_small = estimate("solver: {preconditioner: two_level, coarse_space: a_posteriori, krylov_steps: 40}\n");
  EXPECT_GT(post.krylov_bytes, 9 * post_small.krylov_bytes);
  EXPECT_GT(post.coarse_bytes, 0.0);
  const auto capped = estimate("solver: {preconditioner: two_level, coarse_space: a_posteriori, krylov_steps: 400, rank: 8}\n");
  EXPECT_LT(capped.coarse_bytes, post.coarse_bytes);
  const auto prior = estimate("solver: {preconditioner: two_level, coarse_space: a_priori}\n");
  EXPECT_GT(prior.coarse_bytes, 0.0);  // A Z
  const auto spectrum = estimate("output: {spectrum_steps: 1000}\n");
  EXPECT_GT(spectrum.krylov_bytes, 0.0);
  EXPECT_GT(spectrum.peak_bytes, bd.peak_bytes);
}

// A simulated schedule's Q, U weights are tabled from the angles as P is
// built (1 B a sample), so P counts the same 5 B a sample while it is built
// and in the solve: with an a posteriori set-up the largest phase, the peak is
// the solver's part and the set-up's, nothing more.
TEST(MemoryEstimate, CountsTheSimulatedPointingTabledFromItsAngles) {
  const std::string post = "solver: {preconditioner: two_level, coarse_space: a_posteriori, krylov_steps: 4000}\n";
  for (const std::string polariser : {"", "scan: {polariser: none}\n"}) {
    const auto m = estimate(post + polariser);
    const double n = static_cast<double>(m.size.samples);
    const double solving = m.solver_bytes + m.rhs_bytes + m.krylov_bytes + m.coarse_bytes;
    ASSERT_GT(solving, std::max(m.simulation_bytes, 8 * n + m.solver_bytes + m.rhs_bytes) + m.map_sky_bytes)
        << "the set-up is not the largest";
    EXPECT_NEAR(m.peak_bytes, m.process_bytes + solving, 1.0) << polariser;
  }
  // I Q U against I alone: the 1 B weight index a sample, the runs' bound of
  // 2 B a sample, and the pixel domain's wider vectors.
  const auto iqu = estimate(""), i = estimate("scan: {polariser: none}\n");
  const double n = static_cast<double>(iqu.size.samples), pixels = 1.1 * static_cast<double>(iqu.size.pixels_estimate);
  EXPECT_NEAR(iqu.solver_bytes - i.solver_bytes, (1 + 2) * n + pixels * ((6 * 3 + 2 * 6) - (6 + 2)) * 8, 1.0);
}

// Until the problem is assembled the TOD and the sky at the scan's nside are
// both held (I, Q, U maps), and the process's own part is in every phase: an
// M_BD run with a sky peaks in the simulation (its noise) or the assembly.
TEST(MemoryEstimate, CountsTheSkyMapsHeldThroughAssemblyAndTheProcessItself) {
  const auto s = parse("name: x\nscan: {nside: 128}\nsky: {nside: 128}\n");
  const auto m = estimate_memory(s.runs[0], s.output);
  const double n = static_cast<double>(m.size.samples);
  EXPECT_DOUBLE_EQ(m.map_sky_bytes, 3.0 * 12 * 128 * 128 * 8);
  EXPECT_GT(m.process_bytes, 20.0 * 1024 * 1024);
  EXPECT_NEAR(m.peak_bytes,
              m.process_bytes + m.map_sky_bytes + std::max(m.simulation_bytes, 8 * n + m.solver_bytes + m.rhs_bytes),
              1.0);
  EXPECT_EQ(estimate("").map_sky_bytes, 0.0);  // sky disabled
}

// On N processes each holds about 1/N of the samples and pixels: those
// parts divide, the process itself and the sky do not.
TEST(MemoryEstimate, OnSeveralProcessesCountsEachProcesssShare) {
  const auto s = parse("name: x\nscan: {nside: 128}\nsky: {nside: 128}\n");
  const auto one = estimate_memory(s.runs[0], s.output), two = estimate_memory(s.runs[0], s.output, 2);
  EXPECT_EQ(two.size.samples, one.size.samples);  // the run's size, reported whole
  // The longest interval's noise grid (2^21 points for 1,024,000 samples) and
  // the scan's block do not divide.
  const double fixed = 32.0 * (1 << 21) + 65536.0 * 16;
  EXPECT_NEAR(two.simulation_bytes - fixed, 0.5 * (one.simulation_bytes - fixed), 1.0);
  EXPECT_EQ(two.process_bytes, one.process_bytes);
  EXPECT_EQ(two.map_sky_bytes, one.map_sky_bytes);
  EXPECT_LT(two.peak_bytes, one.peak_bytes);
  EXPECT_GT(two.peak_bytes, 0.5 * one.peak_bytes);
}

// P's runs of one pixel: an import's counted ones at 8 B a run (held only
// where they average 4 samples or more), else the bound of 2 B a sample; on
// two processes each holds half the runs and one more (its share's first).
TEST(MemoryEstimate, CountsAnImportsRunsOfOnePixelFromItsCount) {
  RunSpec r = parse("name: x\nsky: {enabled: false}\n").runs[0];
  r.input.dir = "imported";
  r.input.samples = std::size_t{1} << 20;
  r.input.intervals = 4;
  r.input.nside = 64;
  r.input.n_stokes = 3;
  const std::size_t n = r.input.samples;
  ImportCounts c{5000, true, 0};
  const double bound = estimate_memory(r, {}, 1, &c).solver_bytes;
  c.pixel_runs = n / 8;
  const double counted = estimate_memory(r, {}, 1, &c).solver_bytes;
  EXPECT_NEAR(bound - counted, 2.0 * static_cast<double>(n) - static_cast<double>(PixelRuns::bytes_of(n / 8 + 1)), 1.0);
  c.pixel_runs = n / 2;  // 2 samples a run: not held
  EXPECT_NEAR(bound - estimate_memory(r, {}, 1, &c).solver_bytes, 2.0 * static_cast<double>(n), 1.0);
  c.pixel_runs = n / 8;
  const ImportCounts uncounted{5000, true, 0};
  const double bound2 = estimate_memory(r, {}, 2, &uncounted).solver_bytes;
  EXPECT_NEAR(bound2 - estimate_memory(r, {}, 2, &c).solver_bytes,
              static_cast<double>(n) - static_cast<double>(PixelRuns::bytes_of(n / 16 + 1)), 1.0);
  c.weights_tabled = false;  // dense weights: P indexes no runs
  const ImportCounts dense{5000, false, 0};
  EXPECT_EQ(estimate_memory(r, {}, 1, &c).solver_bytes, estimate_memory(r, {}, 1, &dense).solver_bytes);
}

TEST(MemoryGuard, RefusesARunAboveTheLimitNamingItAndTheWayOut) {
  const auto s = parse("name: x\nsky: {enabled: false}\nsweep:\n  solver.lambda_t: [64, 128]\n");
  const double need = estimate_memory(s.runs[0], s.output).peak_bytes;
  EXPECT_NO_THROW(check_memory(s, {2 * need, "test"}));
  try {
    check_memory(s, {need / 2, "test"});
    FAIL() << "no ResourceError";
  } catch (const ResourceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run 1 (solver.lambda_t=64)"), std::string::npos) << m;
    EXPECT_NE(m.find("(test)"), std::string::npos) << m;
    EXPECT_NE(m.find("--force"), std::string::npos) << m;
  }
}

TEST(MemoryGuard, ReadsTheMachinesAvailableMemory) {
  const auto m = available_memory();
  ASSERT_TRUE(m);
  EXPECT_GT(m->bytes, 1e6);
  EXPECT_EQ(memory_limit(2.0)->bytes, 2.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(memory_limit(2.0)->source, "--memory-limit");
}

}  // namespace
}  // namespace mm::exp
