// `mapmaker export` and `input: {dir: …}` end to end: the arrays and manifest
// have the documented shapes, and solving an export reproduces the simulated
// solve bit for bit (iterations, every residual, the map).
#include <gtest/gtest.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/io/npy_file.hpp"
#include "experiments/io/problem_import.hpp"
#include "experiments/run/validate_problem.hpp"
#include "run_mapmaker.hpp"
#include "tiny_experiment.hpp"

namespace {

namespace fs = std::filesystem;
using mm::exp::read_npy_f8;
using mm::exp::read_npy_header;
using mm::exp::read_npy_int;
using mm::exp::DataError;
using mm::exp::InputSpec;
using mm::exp::read_input_share;
using mm::exp::read_manifest;
using mm::test::mapmaker;
using mm::test::read_tsv;
using mm::test::slurp;

class Export : public mm::test::ScratchDirTest {
 protected:
  Export() : ScratchDirTest("export") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(dir_ / "tiny.yaml") << mm::test::tiny_yaml("{lambda_t: 128, coarse_space: a_priori}",
                                                             "output: {plots: false, maps: true}\n"
                                                             "sweep:\n  noise.fknee_hz: [0.5, 1.0]\n");
  }
  std::string at(const char* name) const { return (dir_ / name).string(); }
};

// Columns of runs.tsv that an import must reproduce (not the times, nor what
// only a simulation knows: case, scan, polariser, fknee_hz).
const std::vector<std::string> kSameColumns{
    "preconditioner", "coarse_space", "dim_z",   "lambda_t",         "intervals",         "samples",
    "pixels",         "excluded_pixels", "iterations", "converged", "reason", "rel_residual", "true_rel_residual",
    "map_err_i_uk",   "map_err_qu_uk",   "setup_a_products"};

void expect_same_runs(const fs::path& a, const fs::path& b) {
  const auto ra = read_tsv(a / "runs.tsv"), rb = read_tsv(b / "runs.tsv");
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_GT(ra.size(), 1u);
  const auto& h = ra[0];
  for (const auto& c : kSameColumns) {
    const auto k = static_cast<std::size_t>(std::find(h.begin(), h.end(), c) - h.begin());
    ASSERT_LT(k, h.size()) << c;
    for (std::size_t i = 1; i < ra.size(); ++i) EXPECT_EQ(ra[i][k], rb[i][k]) << c << " of run " << i;
  }
  // Every residual of every iteration, as written (10 significant digits) …
  EXPECT_EQ(slurp(a / "history.tsv"), slurp(b / "history.tsv"));
  // … and the maps, value for value.
  for (std::size_t i = 1; i < ra.size(); ++i) {
    const std::string name = "run" + std::to_string(i) + "_map.fits";
    for (int col : {1, 2, 3}) {
      Healpix_Map<double> ma, mb;
      read_Healpix_map_from_fits((a / name).string(), ma, col);
      read_Healpix_map_from_fits((b / name).string(), mb, col);
      ASSERT_EQ(ma.Npix(), mb.Npix());
      int differ = 0;
      for (int p = 0; p < ma.Npix(); ++p) differ += ma[p] != mb[p];
      EXPECT_EQ(differ, 0) << name << " column " << col;
    }
  }
}

TEST_F(Export, WritesTheArraysAndAManifestOfTheDocumentedShapes) {
  const auto r = mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "sweep="}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote: exp/manifest.yaml"), std::string::npos) << r.output;
  const YAML::Node m = YAML::LoadFile(at("exp/manifest.yaml"));
  EXPECT_EQ(m["format_version"].as<int>(), 1);
  EXPECT_EQ(m["nside"].as<int>(), 32);
  EXPECT_EQ(m["ordering"].as<std::string>(), "RING");
  EXPECT_EQ(m["stokes"].as<std::string>(), "IQU");
  EXPECT_EQ(m["lambda_t"].as<int>(), 128);
  EXPECT_EQ(m["seed"].as<int>(), 5);
  EXPECT_EQ(m["spec"]["name"].as<std::string>(), "tiny");
  const std::size_t n = 24 * 2 * 1000;
  auto header = [&](const char* name) {
    const auto h = read_npy_header(at("exp/") + m["arrays"][name]["file"].as<std::string>());
    EXPECT_EQ(h.shape, m["arrays"][name]["shape"].as<std::vector<std::size_t>>()) << name;
    return h;
  };
  EXPECT_EQ(header("pixels").shape, (std::vector<std::size_t>{n}));
  EXPECT_EQ(header("tod").shape, (std::vector<std::size_t>{n}));
  EXPECT_EQ(header("ninv_rows").shape, (std::vector<std::size_t>{1, 129}));
  EXPECT_EQ(header("sky").shape, (std::vector<std::size_t>{12 * 32 * 32, 3}));
  const auto hi = header("intervals");
  EXPECT_EQ(read_npy_int(at("exp/intervals.npy"), hi, 0, 1), (std::vector<int64_t>{0, static_cast<int64_t>(n)}));
  const auto hw = header("weights");
  ASSERT_EQ(hw.shape, (std::vector<std::size_t>{n, 3}));
  const auto w = read_npy_f8(at("exp/weights.npy"), hw, 0, n);
  for (std::size_t t = 0; t < n; t += 997) {
    EXPECT_EQ(w[3 * t], 1.0);
    EXPECT_NEAR(w[3 * t + 1] * w[3 * t + 1] + w[3 * t + 2] * w[3 * t + 2], 1.0, 1e-12);
  }
  const auto pix = read_npy_int(at("exp/pixels.npy"), header("pixels"), 0, n);
  for (auto p : pix) ASSERT_TRUE(p >= 0 && p < 12 * 32 * 32);
}

TEST_F(Export, ASweepGoesToOneDirectoryPerRun) {
  const auto r = mapmaker({"export", "tiny.yaml", "--out", "exp"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* d : {"exp/run1", "exp/run2"}) {
    const YAML::Node m = YAML::LoadFile(at(d) + "/manifest.yaml");
    EXPECT_EQ(m["source"]["run"].as<int>(), d[7] - '0');
  }
  EXPECT_EQ(YAML::LoadFile(at("exp/run1/manifest.yaml"))["source"]["label"].as<std::string>(), "noise.fknee_hz=0.5");
  // Different knee frequencies: different N⁻¹ rows.
  EXPECT_NE(slurp(dir_ / "exp/run1/ninv_rows.npy"), slurp(dir_ / "exp/run2/ninv_rows.npy"));
}

// A re-export replaced every .npy and run<k> folder: a user's backup and a
// README in a run folder were removed (issue 31).
TEST_F(Export, AReExportReplacesOnlyWhatTheEarlierExportWrote) {
  ASSERT_EQ(mapmaker({"export", "tiny.yaml", "--out", "exp"}, dir_).status, 0);
  std::ofstream(dir_ / "exp" / "my_own_tod_backup.npy") << "mine";
  fs::create_directories(dir_ / "exp" / "run7");
  std::ofstream(dir_ / "exp" / "run7" / "README") << "notes";
  const auto again = mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "seed=5"}, dir_);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(slurp(dir_ / "exp" / "my_own_tod_backup.npy"), "mine");
  EXPECT_EQ(slurp(dir_ / "exp" / "run7" / "README"), "notes");
  EXPECT_NE(slurp(dir_ / "exp" / "run1" / "manifest.yaml").find("seed: 5"), std::string::npos);
  // A run folder the new export would replace, holding a file of the user's: refused, nothing changed.
  std::ofstream(dir_ / "exp" / "run2" / "README") << "mine too";
  const std::string before = slurp(dir_ / "exp" / "run1" / "manifest.yaml");
  const auto clash = mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "seed=6"}, dir_);
  EXPECT_EQ(clash.status, 2) << clash.output;
  EXPECT_NE(clash.output.find("holds run2, with files that no earlier export wrote"), std::string::npos)
      << clash.output;
  EXPECT_EQ(slurp(dir_ / "exp" / "run1" / "manifest.yaml"), before);
  EXPECT_EQ(slurp(dir_ / "exp" / "run2" / "README"), "mine too");
}

// A run reading an export while it was re-exported solved the old pixels
// with the new TOD, exit 0 (issue 31): the manifest read again after the
// arrays tells the two exports apart.
TEST_F(Export, AnImportThatSeesTheExportChangeWhileReadingItStops) {
  ASSERT_EQ(mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "sweep="}, dir_).status, 0);
  const InputSpec in = read_manifest(at("exp"));
  EXPECT_NO_THROW(read_input_share(in, 0, 1));
  ASSERT_EQ(mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "sweep=", "--set", "seed=9"}, dir_).status, 0);
  try {
    read_input_share(in, 0, 1);
    FAIL() << "a share was read across two exports";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("changed while it was read"), std::string::npos) << e.what();
  }
}

TEST_F(Export, ImportReproducesTheSimulatedSolveBitForBit) {
  const auto sim = mapmaker({"run", "tiny.yaml", "--out", "sim", "--set", "sweep=", "--set",
                             "sweep.solver.preconditioner=[bd, two_level]"},
                            dir_);
  ASSERT_EQ(sim.status, 0) << sim.output;
  ASSERT_EQ(mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "sweep="}, dir_).status, 0);
  std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: exp}\n"
                                      "solver: {coarse_space: a_priori}\n"
                                      "output: {plots: false, maps: true}\n"
                                      "sweep:\n  solver.preconditioner: [bd, two_level]\n";
  const auto imp = mapmaker({"run", "imp.yaml", "--out", "imp"}, dir_);
  ASSERT_EQ(imp.status, 0) << imp.output;
  expect_same_runs(dir_ / "sim", dir_ / "imp");
  const auto rows = read_tsv(dir_ / "imp" / "runs.tsv");
  EXPECT_EQ(rows[1][2], "input");  // the scan column says where the data came from
  EXPECT_EQ(rows[2][4], "two_level");
}

// Flagged samples are exported as pixel −1, and the import marginalises them
// as the simulation did: the same history bit for bit.
TEST_F(Export, FlaggedSamplesTravelAsPixelMinusOneAndSolveAlike) {
  const std::vector<std::string> flags{"--set", "sweep=", "--set", "scan.flags.random_fraction=0.05",
                                       "--set", "scan.flags.chunk_fraction=0.1", "--set",
                                       "scan.flags.chunk_samples=100", "--set", "scan.flags.glitch_k=1"};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), flags.begin(), flags.end());
    return a;
  };
  const auto sim = mapmaker(with({"run", "tiny.yaml", "--out", "sim"}), dir_);
  ASSERT_EQ(sim.status, 0) << sim.output;
  EXPECT_NE(sim.output.find("samples flagged"), std::string::npos) << sim.output;
  ASSERT_EQ(mapmaker(with({"export", "tiny.yaml", "--out", "exp"}), dir_).status, 0);
  std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: exp}\noutput: {plots: false}\n";
  const auto imp = mapmaker({"run", "imp.yaml", "--out", "imp"}, dir_);
  ASSERT_EQ(imp.status, 0) << imp.output;
  EXPECT_EQ(slurp(dir_ / "sim/history.tsv"), slurp(dir_ / "imp/history.tsv"));
}

TEST_F(Export, ImportOfTotalIntensityReproducesTheSolveToo) {
  const std::vector<std::string> i_only{"--set", "sweep=", "--set", "scan.polariser=none", "--set",
                                        "noise.fknee_hz=2"};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), i_only.begin(), i_only.end());
    return a;
  };
  ASSERT_EQ(mapmaker(with({"run", "tiny.yaml", "--out", "sim"}), dir_).status, 0);
  ASSERT_EQ(mapmaker(with({"export", "tiny.yaml", "--out", "exp"}), dir_).status, 0);
  EXPECT_EQ(YAML::LoadFile(at("exp/manifest.yaml"))["stokes"].as<std::string>(), "I");
  std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: exp}\noutput: {plots: false}\n";
  ASSERT_EQ(mapmaker({"run", "imp.yaml", "--out", "imp"}, dir_).status, 0);
  EXPECT_EQ(slurp(dir_ / "sim/history.tsv"), slurp(dir_ / "imp/history.tsv"));
  const auto a = read_tsv(dir_ / "sim/runs.tsv"), b = read_tsv(dir_ / "imp/runs.tsv");
  const auto it = static_cast<std::size_t>(std::find(a[0].begin(), a[0].end(), "map_err_i_uk") - a[0].begin());
  EXPECT_EQ(a[1][it], b[1][it]);
}

// check counts an import's pixels and weight pairs from its arrays: the
// pixel count it prints is the simulation's own, its estimate of the import
// matches the simulated run's solve (P tabled, the same pixel domain), and
// the memory guard takes that estimate, not the manifest's bound of
// min(samples, 12 nside²) pixels and dense weights.
TEST_F(Export, CheckCountsAnImportsPixelsAndWeightPairsFromItsArrays) {
  ASSERT_EQ(mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "sweep="}, dir_).status, 0);
  std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: exp}\noutput: {plots: false}\n";
  const auto sim = mapmaker({"check", "tiny.yaml", "--set", "sweep="}, dir_);
  const auto imp = mapmaker({"check", "imp.yaml"}, dir_);
  ASSERT_EQ(imp.status, 0) << imp.output;
  // The table's row: run, scan, polariser, samples, pixels, excluded…, peak mem, label.
  auto row = [](const std::string& out) {
    std::istringstream in(out.substr(out.find("\n1 ") + 1));
    std::vector<std::string> cells;
    for (std::string c; cells.size() < 4 && in >> c;) cells.push_back(c);
    std::string pixels;
    in >> pixels;
    return std::pair{cells[3], pixels};
  };
  const auto [sim_samples, sim_pixels] = row(sim.output);
  const auto [imp_samples, imp_pixels] = row(imp.output);
  EXPECT_EQ(imp_samples, sim_samples);
  EXPECT_EQ(imp_pixels, sim_pixels) << imp.output;  // exact, without the "~" of a bound
  // The estimate, "about X MiB" on the last line, against limits either side of it.
  const std::string tail = imp.output.substr(imp.output.find("peak memory about ") + 18);
  const double mib = std::stod(tail);
  ASSERT_GT(mib, 0) << imp.output;
  const auto gib = [](double m) { return std::to_string(m / 1024.0); };
  EXPECT_EQ(mapmaker({"check", "imp.yaml", "--memory-limit", gib(mib * 1.05)}, dir_).status, 0);
  const auto refused = mapmaker({"check", "imp.yaml", "--memory-limit", gib(mib * 0.95)}, dir_);
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("needs about"), std::string::npos) << refused.output;
}

TEST_F(Export, ImportRefusesWhatOnlyASimulationHas) {
  ASSERT_EQ(mapmaker({"export", "tiny.yaml", "--out", "exp", "--set", "sweep="}, dir_).status, 0);
  std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: exp}\n";
  auto error_of = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> args{"check", "imp.yaml"};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    const auto r = mapmaker(args, dir_);
    EXPECT_EQ(r.status, 2) << r.output;
    return r.output;
  };
  EXPECT_NE(error_of({"solver.preconditioner=two_level", "solver.coarse_space=a_posteriori"})
                .find("solver.coarse_space: \"a_posteriori\" needs a simulated noise-only previous system"),
            std::string::npos);
  EXPECT_NE(error_of({"noise.realisations=3"}).find("noise.realisations: must be 1 with input.dir"), std::string::npos);
  EXPECT_NE(error_of({"sweep.noise.fknee_hz=[1, 2]"}).find("sweep.noise.fknee_hz: with input.dir"), std::string::npos);
  EXPECT_NE(error_of({"mode=sizes"}).find("mode: must be solve with input.dir"), std::string::npos);
  EXPECT_NE(error_of({"input.dir=nowhere"}).find("input.dir: not a directory: nowhere"), std::string::npos);
  EXPECT_NE(error_of({"input.path=exp"}).find("input.path: unknown key (this section accepts: dir, noise_fit)"),
            std::string::npos);
  // And a check that passes lists the imported samples.
  const auto ok = mapmaker({"check", "imp.yaml"}, dir_);
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("input"), std::string::npos);
  EXPECT_NE(ok.output.find("48000"), std::string::npos) << ok.output;
}

TEST_F(Export, ExportNeedsAnOutDirAndOneTodPerRun) {
  const auto no_out = mapmaker({"export", "tiny.yaml"}, dir_);
  EXPECT_EQ(no_out.status, 2);
  EXPECT_NE(no_out.output.find("export needs --out DIR"), std::string::npos) << no_out.output;
  const auto mc = mapmaker({"export", "tiny.yaml", "--out", "e", "--set", "noise.realisations=2"}, dir_);
  EXPECT_EQ(mc.status, 2);
  EXPECT_NE(mc.output.find("noise.realisations: export writes one TOD per run"), std::string::npos) << mc.output;
  EXPECT_FALSE(fs::exists(dir_ / "e"));
  const auto h = mapmaker({"export", "--help"}, dir_);
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.output.find("manifest.yaml"), std::string::npos);
}

}  // namespace
