// Real data through the binary end to end (issue 30): flagged samples and
// excluded pixels, a focal plane of several detectors, and a noise model
// fitted to the data (`mapmaker fit-noise`, input.noise_fit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_mapmaker.hpp"

namespace {

namespace fs = std::filesystem;

using mm::test::mapmaker;
using mm::test::read_tsv;

class RealData : public mm::test::ScratchDirTest {
 protected:
  RealData() : ScratchDirTest("real_data") {}
};

// The cell of `column` in row `row` (0: the header) of a table.
std::string cell(const std::vector<std::vector<std::string>>& rows, std::size_t row, const std::string& column) {
  const auto& h = rows.at(0);
  const auto at = std::find(h.begin(), h.end(), column);
  if (at == h.end()) throw std::invalid_argument("no column " + column);
  return rows.at(row).at(static_cast<std::size_t>(at - h.begin()));
}

// Every interval of a fit-noise table finds the simulated model of these
// tests (σ² 8.8e-10 K², f_knee 0.3 and 0.6 Hz by turns, α 1.7) within 3 of
// its standard errors.
void expect_simulated_model(const std::vector<std::vector<std::string>>& fit) {
  for (std::size_t r = 1; r < fit.size(); ++r) {
    const double fknee = r % 2 == 1 ? 0.3 : 0.6;  // interval r − 1 takes the list's (r − 1) mod 2
    auto pull = [&](const char* key, double truth) {
      return std::abs(std::stod(cell(fit, r, key)) - truth) / std::stod(cell(fit, r, std::string(key) + "_err"));
    };
    EXPECT_LT(pull("sigma2_k2", 8.8e-10), 3.0) << "interval " << r - 1;
    EXPECT_LT(pull("fknee_hz", fknee), 3.0) << "interval " << r - 1;
    EXPECT_LT(pull("alpha", 1.7), 3.0) << "interval " << r - 1;
  }
}

// Noise-free data with 10 % of the samples flagged at random and 10 % in
// chunks, each flagged sample holding a 1 K glitch, and with the pixels the
// rcond cut excludes: the map is the input sky at every solved pixel, to
// round-off (issue 30). Before, an excluded pixel's sky leaked into its
// neighbours through N⁻¹.
TEST_F(RealData, FlaggedSamplesAndExcludedPixelsLeaveNoTraceInANoiseFreeMap) {
  std::ofstream(dir_ / "nf.yaml")
      << "name: nf\nseed: 11\n"
         "scan: {type: big_circles, nside: 64, circles: {count: 16, revolutions: 2, samples_per_revolution: 2048},\n"
         "       flags: {random_fraction: 0.1, chunk_fraction: 0.1, chunk_samples: 500, glitch_k: 1.0}}\n"
         "sky: {nside: 64, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
         "noise: {enabled: false, fknee_hz: [0.5, 1.0]}\n"
         "solver: {lambda_t: 256, tolerance: 1.0e-12, max_iterations: 3000}\n"
         "output: {plots: false}\n"
         "sweep:\n  scan.flags.random_fraction: [0.0, 0.1]\n";
  const auto t = mapmaker({"run", "nf.yaml", "--out", "nf"}, dir_);
  ASSERT_EQ(t.status, 0) << t.output;
  EXPECT_NE(t.output.find("samples flagged"), std::string::npos) << t.output;
  const auto rows = read_tsv(dir_ / "nf" / "runs.tsv");
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t r = 1; r <= 2; ++r) {
    EXPECT_EQ(cell(rows, r, "converged"), "true") << r;
    EXPECT_GT(std::stoi(cell(rows, r, "excluded_pixels")), 0) << r;
    EXPECT_LT(std::stod(cell(rows, r, "map_err_i_uk")), 1e-6) << r;  // the sky is ~100 µK
    EXPECT_LT(std::stod(cell(rows, r, "map_err_qu_uk")), 1e-6) << r;
  }
}

// A focal plane without a modulated polariser (scan.polariser: fixed): one
// detector sees each pixel at one angle, so Q and U cannot be told apart and
// every pixel is cut; four detectors at 0°, 45°, 90° and 135°, each offset
// from the boresight, recover the noise-free sky to round-off.
TEST_F(RealData, AFocalPlaneOfFourAnglesSolvesIQUWithoutModulation) {
  std::ofstream(dir_ / "fp.yaml")
      << "name: fp\nseed: 3\n"
         "scan:\n  type: grid\n  polariser: fixed\n  nside: 64\n  grid: {patch_deg: 10, lines: 32, passes: 2}\n"
         "  detectors:\n"
         "    - {offset_deg: [-0.3, -0.3], psi_deg: 0}\n    - {offset_deg: [0.3, -0.3], psi_deg: 45}\n"
         "    - {offset_deg: [-0.3, 0.3], psi_deg: 90}\n    - {offset_deg: [0.3, 0.3], psi_deg: 135}\n"
         "sky: {nside: 64, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
         "noise: {enabled: false}\n"
         "solver: {lambda_t: 256, tolerance: 1.0e-12, max_iterations: 2000}\n"
         "output: {plots: false}\n";
  const auto t = mapmaker({"run", "fp.yaml", "--out", "fp"}, dir_);
  ASSERT_EQ(t.status, 0) << t.output;
  const auto rows = read_tsv(dir_ / "fp" / "runs.tsv");
  ASSERT_EQ(rows.size(), 2u);
  auto at = [&](const std::string& c) { return cell(rows, 1, c); };
  EXPECT_EQ(at("intervals"), "4");  // one per detector
  EXPECT_EQ(at("samples"), "128000");
  EXPECT_EQ(at("converged"), "true");
  EXPECT_LT(std::stod(at("map_err_i_uk")), 1e-6);  // the sky is ~100 µK
  EXPECT_LT(std::stod(at("map_err_qu_uk")), 1e-6);
  const auto one = mapmaker({"run", "fp.yaml", "--out", "one", "--set", "scan.detectors=[{psi_deg: 0}]"}, dir_);
  EXPECT_EQ(one.status, 4) << one.output;  // a run failed (docs/experiments.md, "Exit status")
  EXPECT_NE(one.output.find("no pixel left to solve for"), std::string::npos) << one.output;
}

// The noise model of an export fitted per interval (fit-noise), and used
// (input.noise_fit): on a noise-only export the fit finds the simulated
// σ², f_knee and α within 3 of its standard errors in every interval; on
// data with a bright sky, a first map from a wrong guess (f_knee 0.1, α 2,
// against 0.3 and 0.6 and α 1.7) and a fit of its residual give a map as good
// as the true model's, within the noise.
TEST_F(RealData, ANoiseModelFittedToTheDataGivesTheTrueModelsMapWithinTheNoise) {
  std::ofstream(dir_ / "sim.yaml")
      << "name: sim\nseed: 21\n"
         "scan: {type: big_circles, nside: 64, polariser: medium, circles: {count: 8, revolutions: 4, "
         "samples_per_revolution: 4096}}\n"
         "sky: {nside: 64, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
         "noise: {fknee_hz: [0.3, 0.6], alpha: 1.7}\nsolver: {lambda_t: 2048}\noutput: {plots: false}\n";
  for (const auto& [out, sky] : {std::pair{"exp", "true"}, {"noise_only", "false"}}) {
    const auto e = mapmaker({"export", "sim.yaml", "--set", std::string("sky.enabled=") + sky, "--out", out}, dir_);
    ASSERT_EQ(e.status, 0) << e.output;
  }
  const auto f = mapmaker({"fit-noise", "noise_only", "--out", "noise.tsv"}, dir_);
  ASSERT_EQ(f.status, 0) << f.output;
  const auto fit = read_tsv(dir_ / "noise.tsv");
  ASSERT_EQ(fit.size(), 9u);
  expect_simulated_model(fit);
  for (std::size_t r = 1; r < fit.size(); ++r) EXPECT_EQ(cell(fit, r, "converged"), "true");

  // The guess: the fitted table with every model replaced by f_knee 0.1, α 2.
  {
    std::ofstream guess(dir_ / "guess.tsv");
    for (std::size_t r = 0; r < fit.size(); ++r) {
      std::vector<std::string> row = fit[r];
      if (r > 0) row[3] = "8.8e-10", row[5] = "0.1", row[7] = "2";
      for (std::size_t c = 0; c < row.size(); ++c) guess << row[c] << (c + 1 < row.size() ? "\t" : "\n");
    }
  }
  auto solve = [&](const std::string& name, const std::string& noise_fit) {
    std::ofstream(dir_ / (name + ".yaml"))
        << "name: " << name << "\ninput: {dir: exp" << (noise_fit.empty() ? "" : ", noise_fit: " + noise_fit)
        << "}\noutput: {plots: false, maps: true}\nsolver: {lambda_t: 2048, tolerance: 1.0e-8}\n";
    const auto t = mapmaker({"run", name + ".yaml", "--out", name}, dir_);
    EXPECT_EQ(t.status, 0) << t.output;
    const auto rows = read_tsv(dir_ / name / "runs.tsv");
    EXPECT_EQ(cell(rows, 1, "converged"), "true") << name;
    return std::pair{std::stod(cell(rows, 1, "map_err_i_uk")), std::stod(cell(rows, 1, "map_err_qu_uk"))};
  };
  const auto truth = solve("truth", "");  // the export's own rows: the simulated model
  const auto guessed = solve("guessed", "guess.tsv");
  const auto r = mapmaker({"fit-noise", "exp", "--map", "guessed/run1_map.fits", "--out", "fitted.tsv"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto fitted = solve("fitted", "fitted.tsv");
  // Measured at its commit: truth 10.54 / 18.21 uK, guess 11.72 / 19.67, fitted 10.67 / 19.31.
  EXPECT_GT(guessed.first, 1.05 * truth.first);
  EXPECT_LT(fitted.first, 1.03 * truth.first);
  EXPECT_LT(fitted.second, 1.10 * truth.second);
}

// Flagged samples are not noise: a 1 K glitch in each of them (1 % at random
// and 1 % in cuts of 100 samples) is left out of the fit, the gaps filled and
// the white level scaled back, and the simulated model is still found within
// 3 of its standard errors in every interval.
TEST_F(RealData, FlaggedSamplesAreLeftOutOfTheNoiseFit) {
  std::ofstream(dir_ / "sim.yaml")
      << "name: sim\nseed: 21\n"
         "scan: {type: big_circles, nside: 64, polariser: medium, circles: {count: 8, revolutions: 4, "
         "samples_per_revolution: 4096},\n"
         "       flags: {random_fraction: 0.005, chunk_fraction: 0.01, chunk_samples: 100, glitch_k: 1.0}}\n"
         "sky: {enabled: false}\nnoise: {fknee_hz: [0.3, 0.6], alpha: 1.7}\nsolver: {lambda_t: 2048}\n";
  ASSERT_EQ(mapmaker({"export", "sim.yaml", "--out", "exp"}, dir_).status, 0);
  const auto f = mapmaker({"fit-noise", "exp", "--out", "noise.tsv"}, dir_);
  ASSERT_EQ(f.status, 0) << f.output;
  const auto fit = read_tsv(dir_ / "noise.tsv");
  ASSERT_EQ(fit.size(), 9u);
  for (std::size_t r = 1; r < fit.size(); ++r)
    EXPECT_GT(std::stoi(cell(fit, r, "filled_samples")), 100) << "interval " << r - 1;
  expect_simulated_model(fit);  // measured: σ² at most 2.3 of its errors, f_knee 2.7
}

TEST_F(RealData, NoiseFitsAreRefusedByName) {
  std::ofstream(dir_ / "sim.yaml") << "name: sim\nseed: 2\nscan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                      "sky: {enabled: false}\nsolver: {lambda_t: 128}\n";
  ASSERT_EQ(mapmaker({"export", "sim.yaml", "--out", "exp"}, dir_).status, 0);
  ASSERT_EQ(mapmaker({"export", "sim.yaml", "--set", "scan.grid.passes=4", "--out", "other"}, dir_).status, 0);
  const auto no_out = mapmaker({"fit-noise", "exp"}, dir_);
  EXPECT_EQ(no_out.status, 2);
  EXPECT_NE(no_out.output.find("fit-noise needs --out FILE.tsv"), std::string::npos) << no_out.output;
  ASSERT_EQ(mapmaker({"fit-noise", "other", "--out", "other.tsv"}, dir_).status, 0);
  // A table fitted to another export: its intervals are not this one's.
  std::ofstream(dir_ / "use.yaml") << "name: use\ninput: {dir: exp, noise_fit: other.tsv}\n";
  const auto wrong = mapmaker({"check", "use.yaml"}, dir_);
  EXPECT_EQ(wrong.status, 2);
  EXPECT_NE(wrong.output.find("input.noise_fit: other.tsv: row 1 is interval 0 [0, "), std::string::npos) << wrong.output;
  EXPECT_NE(wrong.output.find("a fit of other data?"), std::string::npos) << wrong.output;
  std::ofstream(dir_ / "missing.yaml") << "name: use\ninput: {dir: exp, noise_fit: none.tsv}\n";
  const auto missing = mapmaker({"check", "missing.yaml"}, dir_);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("input.noise_fit: none.tsv"), std::string::npos) << missing.output;
  // A map at another resolution than the export's.
  std::ofstream(dir_ / "m.yaml") << "name: m\nscan: {nside: 64, grid: {lines: 24, passes: 2}}\nsky: {enabled: false}\n"
                                    "solver: {lambda_t: 128}\noutput: {plots: false, maps: true}\n";
  ASSERT_EQ(mapmaker({"run", "m.yaml", "--out", "m"}, dir_).status, 0);
  const auto nside = mapmaker({"fit-noise", "exp", "--map", "m/run1_map.fits", "--out", "x.tsv"}, dir_);
  EXPECT_EQ(nside.status, 1);
  EXPECT_NE(nside.output.find("nside 64, the export's is 32"), std::string::npos) << nside.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.tsv"));
}

}  // namespace
