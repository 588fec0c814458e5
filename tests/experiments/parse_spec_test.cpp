#include "experiments/spec/parse_spec.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "experiments/run/preconditioner_setup.hpp"
#include "experiments/spec/spec_error.hpp"

namespace mm::exp {
namespace {

const std::string kRoot = MAPMAKER_SOURCE_ROOT;

ExperimentSpec parse(const std::string& text, const std::vector<std::string>& sets = {}) {
  YAML::Node root = YAML::Load(text);
  for (const auto& s : sets) apply_override(root, s, "t.yaml");
  return parse_experiment(root, "t.yaml", kRoot);
}

// The message of the SpecError that parsing throws ("" if none).
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse(text, sets);
  } catch (const SpecError& e) {
    return e.what();
  }
  return "";
}

// The name is the results folder under results/: it must not lead out of it.
TEST(ParseSpec, RejectsANameThatIsNotAPlainFolderName) {
  for (const char* name : {"../up", "a/b", "..", ".", "/abs", "a\\\\b"})
    EXPECT_NE(error_of(std::string("name: \"") + name + "\"\n").find("name: must be a plain folder name"),
              std::string::npos)
        << name;
}

TEST(ParseSpec, ACircleScanSpeedSetsTheSamplesPerRevolutionOrIsRefused) {
  // 360° sin(7.5°) = 46.99° per revolution: at 50 Hz and 2°/s, 1175 samples.
  const auto c = parse("name: x\nscan: {type: small_circles, scan_speed_deg_s: 2.0}\n").runs[0].scan.circles;
  EXPECT_EQ(c.samples_per_revolution, 1175u);
  const auto big = parse("name: x\nscan: {type: big_circles, sample_rate_hz: 200, scan_speed_deg_s: 6.0, "
                         "circles: {radius_deg: 89}}\n");
  EXPECT_EQ(big.runs[0].scan.circles.samples_per_revolution, 11998u);  // 359.95° at 0.03° per sample
  EXPECT_EQ(parse("name: x\nscan: {type: small_circles}\n").runs[0].scan.circles.samples_per_revolution, 3906u);
  // Both keys: accepted when they agree, refused naming both when not.
  EXPECT_EQ(parse("name: x\nscan: {type: small_circles, scan_speed_deg_s: 2.0, circles: {samples_per_revolution: "
                  "1175}}\n").runs[0].scan.circles.samples_per_revolution, 1175u);
  const std::string both =
      error_of("name: x\nscan: {type: small_circles, scan_speed_deg_s: 2.0, circles: {samples_per_revolution: 3906}}\n");
  EXPECT_NE(both.find("scan.scan_speed_deg_s"), std::string::npos) << both;
  EXPECT_NE(both.find("scan.circles.samples_per_revolution is 3906"), std::string::npos) << both;
  EXPECT_NE(error_of("name: x\nscan: {type: small_circles, scan_speed_deg_s: 500}\n").find("samples per revolution"),
            std::string::npos);
  // The grid keeps reading it as its line speed.
  EXPECT_EQ(parse("name: x\nscan: {type: grid, scan_speed_deg_s: 2.0}\n").runs[0].scan.grid.scan_speed_deg_s, 2.0);
}

TEST(ParseSpec, ReadsTheStagnationWindowAndRejectsANegativeOne) {
  EXPECT_EQ(parse("name: x\n").runs[0].solver.stagnation_window, 0);
  EXPECT_EQ(parse("name: x\nsolver: {stagnation_window: 500}\n").runs[0].solver.stagnation_window, 500);
  EXPECT_EQ(error_of("name: x\nsolver: {stagnation_window: -5}\n"),
            "t.yaml: solver.stagnation_window: must be >= 0, got -5");
}

TEST(ParseSpec, FillsDefaultsForAMinimalDescription) {
  const auto s = parse("name: x\n");
  ASSERT_EQ(s.runs.size(), 1u);
  const RunSpec& r = s.runs[0];
  EXPECT_EQ(r.scan.type, "grid");
  EXPECT_EQ(r.scan.polariser, sim::Polariser::fast);
  EXPECT_EQ(r.scan.grid.nside, 256);
  EXPECT_DOUBLE_EQ(r.noise.fknee_hz, 1.0);
  EXPECT_DOUBLE_EQ(r.noise.sigma2_k2, 8.8e-10);
  EXPECT_EQ(r.solver.lambda_t, 8192);
  EXPECT_DOUBLE_EQ(r.solver.tolerance, 1e-6);
  EXPECT_EQ(r.sky.seed, r.seed);  // sky seed 0 means the experiment's seed
  EXPECT_NE(r.sky.cl_file.find("FFP10"), std::string::npos);
  EXPECT_EQ(r.solver.threads, 0);  // auto: every core (experiments/spec/thread_count.hpp)
}

TEST(ParseSpec, ThreadsAreAutoOrAPositiveInteger) {
  EXPECT_EQ(parse("name: x\nsolver: {threads: auto}\n").runs[0].solver.threads, 0);
  EXPECT_EQ(parse("name: x\nsolver: {threads: 3}\n").runs[0].solver.threads, 3);
  EXPECT_EQ(error_of("name: x\nsolver: {threads: 0}\n"), "t.yaml: solver.threads: must be >= 1, got 0");
}

TEST(ParseSpec, ReadsEveryKeyOfEverySection) {
  const auto s = parse(R"(
name: full
description: all keys
seed: 7
scan: {type: grid, polariser: medium, nside: 128, sample_rate_hz: 20, scan_speed_deg_s: 0.5,
       grid: {patch_deg: 10, center_lon_deg: 30, center_lat_deg: -20, lines: 64, passes: 4}}
noise: {enabled: false, sigma2_k2: 1e-9, fknee_hz: 0.25, realisation: 3}
sky: {enabled: true, nside: 256, lmax: 300, fwhm_arcmin: 20, seed: 9}
solver: {preconditioner: bd, tolerance: 1e-8, max_iterations: 50, lambda_t: 1024, apodize: true,
         rcond_threshold: 0.01, fft_block: 4096, fft_planning: measure, fft_wisdom: w.dat, threads: 2}
output: {plots: false}
)");
  const RunSpec& r = s.runs.at(0);
  EXPECT_EQ(s.description, "all keys");
  EXPECT_FALSE(s.output.plots);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.scan.polariser, sim::Polariser::medium);
  EXPECT_EQ(r.scan.grid.nside, 128);
  EXPECT_DOUBLE_EQ(r.scan.grid.sample_rate_hz, 20);
  EXPECT_DOUBLE_EQ(r.scan.grid.scan_speed_deg_s, 0.5);
  EXPECT_DOUBLE_EQ(r.scan.grid.patch_deg, 10);
  EXPECT_DOUBLE_EQ(r.scan.grid.center_lon_deg, 30);
  EXPECT_DOUBLE_EQ(r.scan.grid.center_lat_deg, -20);
  EXPECT_EQ(r.scan.grid.lines, 64);
  EXPECT_EQ(r.scan.grid.passes, 4);
  EXPECT_FALSE(r.noise.enabled);
  EXPECT_DOUBLE_EQ(r.noise.sigma2_k2, 1e-9);
  EXPECT_DOUBLE_EQ(r.noise.fknee_hz, 0.25);
  EXPECT_EQ(r.noise.realisation, 3u);
  EXPECT_EQ(r.sky.nside, 256);
  EXPECT_EQ(r.sky.lmax, 300);
  EXPECT_DOUBLE_EQ(r.sky.fwhm_arcmin, 20);
  EXPECT_EQ(r.sky.seed, 9u);
  EXPECT_DOUBLE_EQ(r.solver.tolerance, 1e-8);
  EXPECT_EQ(r.solver.max_iterations, 50);
  EXPECT_EQ(r.solver.lambda_t, 1024);
  EXPECT_TRUE(r.solver.apodize);
  EXPECT_DOUBLE_EQ(r.solver.rcond_threshold, 0.01);
  EXPECT_EQ(r.solver.fft_block, 4096);
  EXPECT_EQ(r.solver.fft_planning, "measure");
  EXPECT_EQ(r.solver.fft_wisdom, "w.dat");
  EXPECT_EQ(r.solver.threads, 2);
}

TEST(ParseSpec, ReadsTheTwoLevelKeys) {
  const auto s = parse(R"(
name: tl
noise: {realisations: 4}
solver: {preconditioner: two_level, coarse_space: a_posteriori, rank: 16, eps_tol: 0.3, variant: adef2,
         krylov_steps: 50, reference_tolerance: 1e-10}
)");
  const SolverSpec& v = s.runs.at(0).solver;
  EXPECT_EQ(v.preconditioner, "two_level");
  EXPECT_EQ(v.coarse_space, "a_posteriori");
  EXPECT_EQ(v.rank, 16);
  EXPECT_DOUBLE_EQ(v.eps_tol, 0.3);
  EXPECT_EQ(v.variant, "adef2");
  EXPECT_EQ(v.krylov_steps, 50);
  EXPECT_DOUBLE_EQ(v.reference_tolerance, 1e-10);
  EXPECT_EQ(s.runs[0].noise.realisations, 4);
  EXPECT_EQ(parse("name: x\n").runs[0].solver.coarse_space, "none");
}

TEST(ParseSpec, TwoLevelNeedsACoarseSpaceAndBdTakesNone) {
  EXPECT_NE(error_of("name: x\nsolver: {preconditioner: two_level}\n")
                .find("solver.coarse_space: missing: solver.preconditioner two_level needs a_priori | a_posteriori"),
            std::string::npos);
  EXPECT_EQ(error_of("name: x\nsolver: {preconditioner: two_level, coarse_space: eigen}\n"),
            "t.yaml: solver.coarse_space: expected none | a_priori | a_posteriori | a_posteriori_cg | "
            "a_posteriori_restart, got \"eigen\"");
  EXPECT_NE(error_of("name: x\nsolver: {preconditioner: two_level, coarse_space: none}\n")
                .find("solver.coarse_space: two_level needs a_priori"),
            std::string::npos);
  // With bd a (valid) coarse space is accepted and not used, so a sweep over the
  // preconditioner can share it.
  EXPECT_EQ(parse("name: x\nsolver: {coarse_space: a_priori}\n").runs[0].solver.coarse_space, "none");
  EXPECT_NE(error_of("name: x\nsolver: {coarse_space: eigen}\n").find("solver.coarse_space: expected none"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nsolver: {variant: adef3}\n").find("solver.variant: expected adef1 | adef2"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nnoise: {realisations: 0}\n").find("noise.realisations: must be >= 1, got 0"),
            std::string::npos);
}

TEST(ParseSpec, UnknownKeyIsNamedWithItsPathAndTheAcceptedKeys) {
  const std::string e = error_of("name: x\nnoise: {fknee: 1}\n");
  EXPECT_NE(e.find("t.yaml: noise.fknee: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("fknee_hz"), std::string::npos) << e;
  EXPECT_NE(error_of("name: x\nscan: {grid: {line: 3}}\n").find("scan.grid.line: unknown key"), std::string::npos);
  EXPECT_NE(error_of("name: x\nsolvr: {}\n").find("solvr: unknown key"), std::string::npos);
}

TEST(ParseSpec, OutOfRangeValueIsNamedWithTheRuleAndTheValue) {
  EXPECT_EQ(error_of("name: x\nnoise: {fknee_hz: -1}\n"), "t.yaml: noise.fknee_hz: must be >= 0, got -1");
  EXPECT_NE(error_of("name: x\nscan: {nside: 100}\n").find("scan.nside: must be a power of two"), std::string::npos);
  EXPECT_NE(error_of("name: x\nsolver: {tolerance: 2}\n").find("solver.tolerance: must be < 1"), std::string::npos);
  EXPECT_NE(error_of("name: x\nsolver: {max_iterations: 0}\n").find("solver.max_iterations: must be >= 1, got 0"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nsolver: {lambda_t: 100, fft_block: 128}\n").find("solver.fft_block"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nscan: {nside: 512}\nsky: {nside: 256}\n").find("sky.nside: must be >= scan.nside"),
            std::string::npos);
}

TEST(ParseSpec, AConsecutiveLayoutNeedsAPatternAtLeastAsLongAsTheScan) {
  const auto s = parse("name: x\nscan: {type: big_circles, circles: {count: 32, layout: consecutive}}\n");
  EXPECT_EQ(s.runs.at(0).scan.circles.layout, sim::CircleLayout::consecutive);
  EXPECT_EQ(s.runs.at(0).scan.circles.pattern_circles, 2048);
  EXPECT_EQ(error_of("name: x\nscan: {type: big_circles, circles: {count: 32, layout: consecutive, pattern_circles: 16}}\n"),
            "t.yaml: scan.circles.pattern_circles: must be >= scan.circles.count (32) with layout consecutive, got 16");
  EXPECT_NE(error_of("name: x\nscan: {type: big_circles, circles: {layout: first}}\n").find("scan.circles.layout"),
            std::string::npos);
}

// An empty key path, or one with an empty part, was a null dereference (issue 31).
TEST(ParseSpec, AnEmptySweptKeyPathIsNamedNotACrash) {
  EXPECT_EQ(error_of("name: x\nsweep: {'': [1, 2]}\n"),
            "t.yaml: sweep.: expected a key path such as noise.fknee_hz, got ''");
  EXPECT_EQ(error_of("name: x\nsweep: {zip: {'': [1, 2]}}\n"),
            "t.yaml: sweep.zip.: expected a key path such as noise.fknee_hz, got ''");
  EXPECT_NE(error_of("name: x\nsweep: {'noise..fknee_hz': [1, 2]}\n").find("got 'noise..fknee_hz'"),
            std::string::npos);
}

// 64 swept keys of 2 values wrapped the run count to 0 ("valid, 0 runs"), and
// 10¹⁰ runs were expanded one by one (issue 31): both are refused up front.
TEST(ParseSpec, ASweepOfTooManyRunsIsRefusedBeforeItIsExpanded) {
  std::string wrap = "name: x\nsweep:\n";
  for (int i = 0; i < 64; ++i) wrap += "  noise.k" + std::to_string(i) + ": [1, 2]\n";
  EXPECT_EQ(error_of(wrap), "t.yaml: sweep: gives 1.84e+19 runs (64 swept keys), more than 100000 in one file: split "
                            "the sweep over several files");
  std::string big = "name: x\nsweep:\n";
  for (const char* key : {"seed", "noise.realisation"}) {
    big += std::string("  ") + key + ": [";
    for (int i = 0; i < 400; ++i) big += (i ? ", " : "") + std::to_string(i + 1);
    big += "]\n";
  }
  EXPECT_NE(error_of(big).find("gives 1.6e+05 runs (2 swept keys)"), std::string::npos) << error_of(big);
  // Below the limit: 200 × 200 runs expand.
  std::string ok = "name: x\nsweep:\n  seed: [";
  for (int i = 0; i < 200; ++i) ok += (i ? ", " : "") + std::to_string(i + 1);
  ok += "]\n  noise.realisation: [";
  for (int i = 0; i < 200; ++i) ok += (i ? ", " : "") + std::to_string(i);
  ok += "]\n";
  EXPECT_EQ(parse(ok).runs.size(), 40000u);
}

// lines × passes of 2³¹ each wrapped the sample count and looped in the FFT
// block choice (issue 31): a scan above 1e13 samples is refused with its size.
TEST(ParseSpec, AScanOfMoreSamplesThanAnyMachineHoldsIsRefused) {
  EXPECT_EQ(error_of("name: x\nscan: {grid: {lines: 2147483647, passes: 2147483647}}\n"),
            "t.yaml: scan.grid: gives 4.61e+21 samples (3.69e+10 TB of TOD alone), more than the 1e13 an experiment "
            "may have: shrink the scan");
  EXPECT_NE(error_of("name: x\nscan: {type: big_circles, polariser: slow, circles: {count: 2000000000, revolutions: "
                     "2000000000}}\n")
                .find("scan.circles: gives"),
            std::string::npos);
  EXPECT_EQ(parse("name: x\nscan: {grid: {lines: 100000, passes: 1000}}\n").runs.size(), 1u);  // 4e10: allowed
}

// a_posteriori_cg's prior solve: a third of the tolerance unless set.
TEST(ParseSpec, ThePriorToleranceIsAThirdOfTheToleranceUnlessSet) {
  EXPECT_DOUBLE_EQ(prior_pcg_tolerance(parse("name: x\nsolver: {tolerance: 3e-6}\n").runs.at(0).solver), 1e-6);
  EXPECT_DOUBLE_EQ(
      prior_pcg_tolerance(parse("name: x\nsolver: {tolerance: 1e-5, prior_tolerance: 1e-9}\n").runs.at(0).solver),
      1e-9);
  EXPECT_EQ(error_of("name: x\nsolver: {prior_tolerance: 1}\n"), "t.yaml: solver.prior_tolerance: must be < 1, got 1");
  EXPECT_NE(error_of("name: x\nsolver: {prior_tolerance: -1}\n").find("solver.prior_tolerance: must be >= 0"),
            std::string::npos);
}

TEST(ParseSpec, RegeneratedPriorVectorsAreForThePcgPriorOnly) {
  EXPECT_EQ(parse("name: x\nsolver: {preconditioner: two_level, coarse_space: a_posteriori_cg, prior_vectors: "
                  "regenerated}\n")
                .runs.at(0)
                .solver.prior_vectors,
            "regenerated");
  EXPECT_NE(error_of("name: x\nsolver: {preconditioner: two_level, coarse_space: a_posteriori, prior_vectors: "
                     "regenerated}\n")
                .find("solver.prior_vectors: regenerated is for coarse_space a_posteriori_cg"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nsolver: {prior_vectors: dropped}\n").find("solver.prior_vectors"), std::string::npos);
  // Ignored with bd, as coarse_space is, so that a sweep over the preconditioner can share it.
  EXPECT_EQ(parse("name: x\nsolver: {preconditioner: bd, prior_vectors: regenerated}\n").runs.at(0).solver.prior_vectors,
            "kept");
}

// 1e400 was "expected a number" and an out-of-range hexadecimal integer
// "expected an integer" (issue 31): both are numbers, out of range.
TEST(ParseSpec, ANumberBeyondItsTypesRangeIsSaidToBeOutOfRange) {
  EXPECT_EQ(error_of("name: x\nnoise: {sigma2_k2: 1e400}\n"),
            "t.yaml: noise.sigma2_k2: out of range of a double (magnitudes from about 2.2e-308 to 1.8e308, or 0), got "
            "1e400");
  EXPECT_NE(error_of("name: x\nsolver: {max_iterations: 0xFFFFFFFFFF}\n")
                .find("solver.max_iterations: must be an integer from 1 to 2147483647, got 0xFFFFFFFFFF"),
            std::string::npos)
      << error_of("name: x\nsolver: {max_iterations: 0xFFFFFFFFFF}\n");
  EXPECT_EQ(parse("name: x\nsolver: {max_iterations: 0x10}\n").runs.at(0).solver.max_iterations, 16);
  // "-0" is zero, not a negative ("must be >= 0, got -0").
  EXPECT_EQ(parse("name: x\nnoise: {realisation: -0}\n").runs.at(0).noise.realisation, 0u);
  // A sampling rate of 1e12 Hz at 1°/s: samples per revolution past a long
  // ("-9223372036854775808 samples … slow it down").
  EXPECT_NE(error_of("name: x\nscan: {type: small_circles, sample_rate_hz: 1e12, scan_speed_deg_s: 1}\n")
                .find("scan.scan_speed_deg_s: gives 4.69894e+13 samples per revolution"),
            std::string::npos)
      << error_of("name: x\nscan: {type: small_circles, sample_rate_hz: 1e12, scan_speed_deg_s: 1}\n");
}

TEST(ParseSpec, WrongTypeIsNamedWithTheExpectedType) {
  EXPECT_EQ(error_of("name: x\nsolver: {max_iterations: 1.5}\n"),
            "t.yaml: solver.max_iterations: expected an integer, got 1.5");
  EXPECT_EQ(error_of("name: x\nnoise: {fknee_hz: fast}\n"), "t.yaml: noise.fknee_hz: expected a number, got fast");
  EXPECT_EQ(error_of("name: x\nnoise: {enabled: maybe}\n"), "t.yaml: noise.enabled: expected true or false, got maybe");
  EXPECT_NE(error_of("name: x\nnoise: [1, 2]\n").find("noise: expected a mapping"), std::string::npos);
  // An unsigned key given a negative integer: the rule it breaks, not its type.
  EXPECT_EQ(error_of("name: x\nnoise: {realisation: -2}\n"), "t.yaml: noise.realisation: must be >= 0, got -2");
}

TEST(ParseSpec, ChoicesListTheAllowedValues) {
  EXPECT_EQ(error_of("name: x\nsolver: {preconditioner: bj2}\n"),
            "t.yaml: solver.preconditioner: expected none | bd | two_level, got \"bj2\"");
  EXPECT_NE(error_of("name: x\nscan: {polariser: spinning}\n").find("scan.polariser: expected fast | medium | slow | none"),
            std::string::npos);
}

TEST(ParseSpec, MissingFileIsNamedWithItsKey) {
  EXPECT_EQ(error_of("name: x\nsky: {cl_file: no/such/file.dat}\n"),
            "t.yaml: sky.cl_file: file not found: no/such/file.dat");
  // A disabled sky needs no table.
  EXPECT_EQ(error_of("name: x\nsky: {enabled: false, cl_file: no/such/file.dat}\n"), "");
}

TEST(ParseSpec, NameIsRequiredAndMustBeAFolderName) {
  EXPECT_NE(error_of("seed: 1\n").find("name: missing"), std::string::npos);
  EXPECT_NE(error_of("name: ../up\n").find("name: must be a plain folder name"), std::string::npos);
}

TEST(ParseSpec, SweepExpandsTheCartesianProductFirstKeySlowest) {
  const auto s = parse("name: x\nsweep:\n  noise.fknee_hz: [0.5, 1.0]\n  solver.lambda_t: [256, 1024, 4096]\n");
  ASSERT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(s.swept_keys, (std::vector<std::string>{"noise.fknee_hz", "solver.lambda_t"}));
  EXPECT_DOUBLE_EQ(s.runs[0].noise.fknee_hz, 0.5);
  EXPECT_EQ(s.runs[0].solver.lambda_t, 256);
  EXPECT_EQ(s.runs[2].solver.lambda_t, 4096);
  EXPECT_DOUBLE_EQ(s.runs[3].noise.fknee_hz, 1.0);
  EXPECT_EQ(s.runs[3].solver.lambda_t, 256);
  EXPECT_EQ(s.runs[5].index, 6);
  EXPECT_EQ(s.runs[4].label, "noise.fknee_hz=1.0 solver.lambda_t=1024");
}

TEST(ParseSpec, SweptMappingsAreMergedIntoTheirSection) {
  // The file's solver keys, --set and another swept key survive a swept
  // solver mapping; one point's mapping does not leak into the next.
  const auto s = parse(
      "name: x\nsolver: {apodize: true, tolerance: 1.0e-8}\nsweep:\n  solver.lambda_t: [512, 2048]\n"
      "  solver:\n    - {preconditioner: bd}\n    - {preconditioner: two_level, coarse_space: a_priori, rank: 2}\n",
      {"solver.max_iterations=77"});
  ASSERT_EQ(s.runs.size(), 4u);
  for (const auto& r : s.runs) {
    EXPECT_TRUE(r.solver.apodize) << r.label;
    EXPECT_DOUBLE_EQ(r.solver.tolerance, 1e-8) << r.label;
    EXPECT_EQ(r.solver.max_iterations, 77) << r.label;
  }
  EXPECT_EQ(s.runs[0].solver.lambda_t, 512);
  EXPECT_EQ(s.runs[3].solver.lambda_t, 2048);
  EXPECT_EQ(s.runs[1].solver.rank, 2);
  EXPECT_EQ(s.runs[2].solver.preconditioner, "bd");
  EXPECT_EQ(s.runs[2].solver.rank, 0);
  EXPECT_EQ(s.runs[2].solver.coarse_space, "none");
}

TEST(ParseSpec, SweepValuesAreCheckedLikeTheFile) {
  const std::string e = error_of("name: x\nsweep:\n  noise.fknee_hz: [0.5, -1]\n");
  EXPECT_NE(e.find("noise.fknee_hz: must be >= 0, got -1 (in the sweep point noise.fknee_hz=-1)"), std::string::npos)
      << e;
  EXPECT_NE(error_of("name: x\nsweep:\n  noise.fknee: [1]\n").find("noise.fknee: unknown key"), std::string::npos);
  EXPECT_NE(error_of("name: x\nsweep:\n  noise.fknee_hz: 1\n").find("sweep.noise.fknee_hz: expected a non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nsweep:\n  name: [a, b]\n").find("sweep.name: only scan, noise, sky, solver"),
            std::string::npos);
}

TEST(ParseSpec, OverridesAreTypedAndCheckedLikeTheFile) {
  const auto s = parse("name: x\nnoise: {fknee_hz: 1}\n", {"noise.fknee_hz=0.25", "solver.apodize=true"});
  EXPECT_DOUBLE_EQ(s.runs[0].noise.fknee_hz, 0.25);
  EXPECT_TRUE(s.runs[0].solver.apodize);
  EXPECT_EQ(error_of("name: x\n", {"noise.fknee_hz=-3"}), "t.yaml: noise.fknee_hz: must be >= 0, got -3");
  EXPECT_NE(error_of("name: x\n", {"noise.fnee=1"}).find("noise.fnee: unknown key"), std::string::npos);
  EXPECT_NE(error_of("name: x\n", {"noise.fknee_hz"}).find("--set expects key.path=value"), std::string::npos);
  EXPECT_NE(error_of("name: x\n", {"name.sub=1"}).find("'name' is not a section"), std::string::npos);
}

TEST(ParseSpec, OverrideCanAddASweepAxis) {
  const auto s = parse("name: x\n", {"sweep.noise.fknee_hz=[0.5, 2]"});
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(s.runs[1].noise.fknee_hz, 2.0);
}

TEST(ParseSpec, ResolvedYamlRecordsTheOverrides) {
  const auto s = parse("name: x\n", {"noise.fknee_hz=0.125"});
  const YAML::Node back = YAML::Load(s.resolved_yaml);
  EXPECT_DOUBLE_EQ(back["noise"]["fknee_hz"].as<double>(), 0.125);
}

TEST(LoadExperiment, MissingOrBrokenFilesAreErrors) {
  EXPECT_THROW(load_experiment("/nonexistent/x.yaml", {}, kRoot), SpecError);
  EXPECT_NO_THROW(load_experiment(kRoot + "/experiments/quickstart.yaml", {}, kRoot));
}

}  // namespace
}  // namespace mm::exp

namespace mm::exp {
namespace {

TEST(ParseSpecSweep, AZipGroupVariesItsKeysTogetherAndIsCrossedWithTheOtherKeys) {
  const auto s = parse(
      "name: x\nsweep:\n  zip:\n    scan.sample_rate_hz: [50, 200]\n    scan.scan_speed_deg_s: [1, 4]\n"
      "  noise.fknee_hz: [0.5, 1.0, 2.0]\n");
  ASSERT_EQ(s.runs.size(), 6u);  // 2 zipped points × 3
  EXPECT_DOUBLE_EQ(s.runs[0].scan.sample_rate_hz, 50);
  EXPECT_DOUBLE_EQ(s.runs[0].scan.grid.scan_speed_deg_s, 1);
  EXPECT_DOUBLE_EQ(s.runs[2].noise.fknee_hz, 2.0);
  EXPECT_DOUBLE_EQ(s.runs[3].scan.sample_rate_hz, 200);
  EXPECT_DOUBLE_EQ(s.runs[3].scan.grid.scan_speed_deg_s, 4);
  EXPECT_DOUBLE_EQ(s.runs[3].noise.fknee_hz, 0.5);
  EXPECT_EQ(s.runs[3].label, "scan.sample_rate_hz=200 scan.scan_speed_deg_s=4 noise.fknee_hz=0.5");
  EXPECT_EQ(s.swept_keys, (std::vector<std::string>{"scan.sample_rate_hz", "scan.scan_speed_deg_s", "noise.fknee_hz"}));
}

TEST(ParseSpecSweep, ZippedListsOfDifferentLengthsOrANonMappingZipAreRefused) {
  EXPECT_EQ(error_of("name: x\nsweep:\n  zip:\n    scan.sample_rate_hz: [50, 200, 100]\n    scan.scan_speed_deg_s: [1, 4]\n"),
            "t.yaml: sweep.zip.scan.scan_speed_deg_s: has 2 values, sweep.zip.scan.sample_rate_hz has 3: zipped lists "
            "need one length");
  EXPECT_NE(error_of("name: x\nsweep:\n  zip: [1, 2]\n").find("t.yaml: sweep.zip: expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("name: x\nsweep:\n  zip:\n    output.plots: [true]\n").find("sweep.zip.output.plots: only scan"),
            std::string::npos);
}

TEST(ParseSpec, AScanSectionNoRunUsesIsRefusedUnlessASweepUsesItsType) {
  EXPECT_EQ(error_of("name: x\nscan: {type: big_circles, grid: {lines: 24}}\n"),
            "t.yaml: scan.grid: given, but no run uses a grid scan (scan.type is big_circles in every run): remove it "
            "or change scan.type");
  EXPECT_NE(error_of("name: x\nscan: {circles: {count: 4}}\n").find("t.yaml: scan.circles: given, but no run uses a "
                                                                    "circle scan"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nsweep:\n  scan.circles.count: [4, 8]\n").find("t.yaml: sweep.scan.circles.count: given"),
            std::string::npos);
  EXPECT_EQ(parse("name: x\nscan: {circles: {count: 4}, grid: {lines: 24}}\nsweep:\n  scan.type: [grid, big_circles]\n")
                .runs.size(),
            2u);
}

// Issue 16: a list as a key, an empty sweep and yaml-cpp's own errors are
// spec errors (exit status 2) naming the file, never a library message alone.
TEST(LoadExperiment, AListAsAKeyOrAnEmptySweepIsASpecErrorNamingTheFileAndLine) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("parse_spec_keys_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto message = [&](const std::string& text) -> std::string {
    std::ofstream((dir / "k.yaml").string()) << text;
    try {
      load_experiment((dir / "k.yaml").string(), {}, kRoot);
    } catch (const SpecError& e) {
      return e.what();
    }
    return "";
  };
  const std::string file = (dir / "k.yaml").string();
  EXPECT_EQ(message("name: a\n? [x, y]\n: 1\n"), file + ": line 2: a key must be a plain name, got a list");
  EXPECT_EQ(message("name: a\nnoise:\n  ? {x: 1}\n  : 1\n"), file + ": noise: line 3: a key must be a plain name, got a mapping");
  EXPECT_EQ(message("name: a\nsweep: {}\n"), file + ": sweep: is empty: leave it out for a single run");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mm::exp
