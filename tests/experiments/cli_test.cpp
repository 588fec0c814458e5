// The mapmaker binary end to end, on a tiny experiment (a few seconds).
#include <gtest/gtest.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/fitshandle.h>
#include <healpix_cxx/healpix_map_fitsio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "plots/gnuplot.hpp"
#include "run_mapmaker.hpp"
#include "tiny_experiment.hpp"

namespace {

namespace fs = std::filesystem;

using mm::test::column;
using mm::test::mapmaker;
using mm::test::read_tsv;
using mm::test::slurp;

class Cli : public mm::test::TinyExperimentTest {
 protected:
  Cli() : TinyExperimentTest("cli") {}
};

TEST_F(Cli, RunWritesTablesHistoryTheSpecAndAPlot) {
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"runs.tsv", "history.tsv", "spec.yaml", "convergence.png"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "runs.tsv.partial"));
  const auto runs = read_tsv(dir_ / "out" / "runs.tsv");
  ASSERT_EQ(runs.size(), 3u);
  const auto& h = runs[0];
  for (const char* col : {"run", "case", "scan", "polariser", "preconditioner", "coarse_space", "dim_z", "lambda_t",
                          "fknee_hz", "intervals", "ranks", "threads", "samples", "pixels", "iterations", "converged",
                          "rel_residual", "setup_s", "solve_s", "iter_s"})
    EXPECT_NE(std::find(h.begin(), h.end(), col), h.end()) << col;
  auto col = [&](const std::string& name) { return std::find(h.begin(), h.end(), name) - h.begin(); };
  std::size_t expected_history = 1;  // header
  for (std::size_t i = 1; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i][static_cast<std::size_t>(col("converged"))], "true");
    EXPECT_EQ(runs[i][static_cast<std::size_t>(col("preconditioner"))], "bd");
    EXPECT_LT(std::stod(runs[i][static_cast<std::size_t>(col("rel_residual"))]), 1e-6);
    expected_history += std::stoul(runs[i][static_cast<std::size_t>(col("iterations"))]) + 1;
  }
  EXPECT_EQ(runs[1][static_cast<std::size_t>(col("fknee_hz"))], "0.5");
  EXPECT_EQ(read_tsv(dir_ / "out" / "history.tsv").size(), expected_history);
  EXPECT_NE(r.output.find("table: out/runs.tsv"), std::string::npos) << r.output;
}

TEST_F(Cli, TwoLevelRunsReportTheirCoarseSpaceAndBeatBd) {
  std::ofstream(dir_ / "tl.yaml") << "name: tl\nseed: 5\n"
                                     "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                     "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                     "noise: {realisations: 2}\n"
                                     "solver: {lambda_t: 128, preconditioner: two_level, coarse_space: a_posteriori_cg,"
                                     " eps_tol: 0.3}\n";
  const auto t = mapmaker({"run", "tl.yaml", "--out", "tl"}, dir_);
  ASSERT_EQ(t.status, 0) << t.output;
  const auto rows = read_tsv(dir_ / "tl" / "runs.tsv");
  ASSERT_EQ(rows.size(), 3u);  // two realisations
  const auto& h = rows[0];
  auto at = [&](std::size_t row, const std::string& c) {
    return rows[row][static_cast<std::size_t>(std::find(h.begin(), h.end(), c) - h.begin())];
  };
  // The first solve (M_BD) yields Z_D for the second.
  EXPECT_EQ(at(1, "preconditioner"), "bd");
  EXPECT_EQ(at(2, "preconditioner"), "two_level");
  EXPECT_EQ(at(2, "coarse_space"), "a_posteriori_cg");
  EXPECT_GT(std::stoi(at(2, "dim_z")), 0);
  EXPECT_EQ(at(2, "realisation"), "1");
  EXPECT_NE(at(2, "ritz_values"), "-");
  EXPECT_LT(std::stoi(at(2, "iterations")), std::stoi(at(1, "iterations")));
  EXPECT_EQ(at(2, "converged"), "true");
}

// solver.prior_vectors regenerated forms Z_D from T_m's resolved pairs like
// kept vectors without products do (az_from_krylov: false), from a second
// solve instead of held vectors: the same dim Z and iterations, both for a
// prior solve (one realisation) and for a series' first solve.
TEST_F(Cli, RegeneratedPriorVectorsGiveTheKeptVectorsCoarseSpace) {
  for (const char* realisations : {"1", "2"}) {
    std::vector<std::vector<std::vector<std::string>>> tables;
    for (const char* vectors : {"kept", "regenerated"}) {
      const std::string name = std::string("pv_") + vectors + realisations;
      std::ofstream(dir_ / (name + ".yaml"))
          << "name: " << name << "\nseed: 5\n"
          << "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
             "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
          << "noise: {realisations: " << realisations << "}\n"
          << "solver: {lambda_t: 128, preconditioner: two_level, coarse_space: a_posteriori_cg, eps_tol: 0.3,"
             " az_from_krylov: false, prior_vectors: " << vectors << "}\n";
      const auto t = mapmaker({"run", name + ".yaml", "--out", name}, dir_);
      ASSERT_EQ(t.status, 0) << t.output;
      EXPECT_EQ(t.output.find("differs from the first"), std::string::npos) << t.output;
      tables.push_back(read_tsv(dir_ / name / "runs.tsv"));
    }
    const auto& h = tables[0][0];
    auto at = [&](std::size_t table, std::size_t row, const std::string& c) {
      return tables[table][row][static_cast<std::size_t>(std::find(h.begin(), h.end(), c) - h.begin())];
    };
    const std::size_t last = tables[0].size() - 1;
    ASSERT_EQ(tables[1].size(), tables[0].size());
    EXPECT_EQ(at(0, last, "preconditioner"), "two_level");
    EXPECT_GT(std::stoi(at(0, last, "dim_z")), 0);
    for (const char* c : {"preconditioner", "dim_z", "iterations", "converged", "ritz_values"})
      EXPECT_EQ(at(1, last, c), at(0, last, c)) << c << " with " << realisations << " realisation(s)";
  }
}

// A noise slope above 2 cut to a short band gives N⁻¹ rows with a negative
// sum, which corrupts the I map's large scales silently: warned, naming the
// cure; the paper's slope 2 is not.
TEST_F(Cli, AnNinvRowNegativeAtZeroFrequencyIsWarned) {
  std::ofstream(dir_ / "steep.yaml") << "name: steep\nseed: 5\n"
                                        "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                        "sky: {enabled: false}\n"
                                        "solver: {lambda_t: 128, max_iterations: 50}\n"
                                        "output: {plots: false}\n"
                                        "sweep:\n  noise.alpha: [2.0, 2.5]\n";
  const auto t = mapmaker({"run", "steep.yaml", "--out", "steep"}, dir_);
  ASSERT_EQ(t.status, 0) << t.output;  // unconverged runs (max_iterations 50) fail only with --strict
  const auto warned = t.output.find("sum to a negative value");
  ASSERT_NE(warned, std::string::npos) << t.output;
  EXPECT_NE(t.output.find("solver.lambda_t or solver.apodize"), std::string::npos) << t.output;
  // Once, for the steep run only: the line names run 2's progress after it.
  EXPECT_EQ(t.output.find("sum to a negative value", warned + 1), std::string::npos) << t.output;
  EXPECT_LT(t.output.find("run 2/2"), warned) << t.output;
}

// A Monte-Carlo series restarted per solve: every solve harvests its own Z_D
// from M_BD (the second used to start from the first one's spent
// preconditioner, a null one: undefined behaviour, caught by the sanitized run).
TEST_F(Cli, EverySolveOfARestartedMonteCarloSeriesHarvestsItsOwnCoarseSpace) {
  std::ofstream(dir_ / "rs.yaml") << "name: rs\nseed: 5\n"
                                     "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                     "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                     "noise: {realisations: 3}\n"
                                     "solver: {lambda_t: 128, preconditioner: two_level, coarse_space: a_posteriori_restart,"
                                     " harvest_iterations: 20, eps_tol: 0.5}\n";
  const auto t = mapmaker({"run", "rs.yaml", "--out", "rs"}, dir_);
  ASSERT_EQ(t.status, 0) << t.output;
  const auto rows = read_tsv(dir_ / "rs" / "runs.tsv");
  ASSERT_EQ(rows.size(), 4u);  // three realisations
  const auto& h = rows[0];
  auto at = [&](std::size_t row, const std::string& c) {
    return rows[row][static_cast<std::size_t>(std::find(h.begin(), h.end(), c) - h.begin())];
  };
  for (std::size_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(at(k, "coarse_space"), "a_posteriori_restart") << k;
    EXPECT_EQ(at(k, "realisation"), std::to_string(k - 1));
    EXPECT_GT(std::stoi(at(k, "dim_z")), 0) << k;
    EXPECT_EQ(at(k, "converged"), "true") << k;
  }
}

// tiny.yaml's grid as a Monte-Carlo series for the two-level series tests:
// `realisations` right-hand sides, a_posteriori_cg (eps_tol 0.5, and the
// solver keys in `extra`, ", key: value" each) solved to 1e-10.
void write_series_yaml(const fs::path& file, int realisations, const std::string& extra) {
  std::ofstream(file) << mm::test::tiny_yaml("{lambda_t: 128, tolerance: 1e-10, preconditioner: two_level, "
                                             "coarse_space: a_posteriori_cg, eps_tol: 0.5" + extra + "}",
                                             "noise: {realisations: " + std::to_string(realisations) +
                                                 ", fknee_hz: 2}\noutput: {plots: false}\n");
}

// solver.refine_solves: Z_D of a Monte-Carlo series refined after solves 2
// and 3 on span{Z_D, their directions}. Every solve still converges, with
// A-DEF2's invariant held, to the maps of the same series solved with M_BD
// (the map errors agree to the tolerance's digits); the log names each
// refinement, and dim Z never falls (minimax: span{Z_D, P} has at least Z_D's
// pairs below eps_tol); once refined, the solves take fewer iterations
// (docs/performance.md, "Refining Z_D along the series").
TEST_F(Cli, ARefinedMonteCarloSeriesGivesTheMapsOfMbd) {
  write_series_yaml(dir_ / "mc.yaml", 5, "");
  auto series = [&](const std::string& out, const std::string& set) {
    const auto t = mapmaker({"run", "mc.yaml", "--out", out, "--set", set}, dir_);
    EXPECT_EQ(t.status, 0) << t.output;
    return std::make_pair(read_tsv(dir_ / out / "runs.tsv"), t.output);
  };
  const auto [refined, log] = series("refined", "solver.refine_solves=2");
  const auto plain = series("plain", "solver.refine_solves=0").first;
  const auto bd = series("bd", "solver.preconditioner=bd").first;
  ASSERT_EQ(refined.size(), 6u);
  EXPECT_NE(log.find("coarse space refined on span(Z_D, the "), std::string::npos) << log;
  EXPECT_NE(log.find("directions of solve 3): dimension"), std::string::npos) << log;
  const auto& h = refined[0];
  for (std::size_t k = 1; k <= 5; ++k) {
    EXPECT_EQ(refined[k][column(h, "converged")], "true") << k;
    if (k > 1) {  // the first is M_BD's
      EXPECT_LE(std::stod(refined[k][column(h, "max_coarse_drift")]), 1e-8) << k;
    }
    for (const char* err : {"map_err_i_uk", "map_err_qu_uk"})
      EXPECT_NEAR(std::stod(refined[k][column(h, err)]), std::stod(bd[k][column(h, err)]),
                  1e-6 * std::stod(bd[k][column(h, err)]))
          << err << " " << k;
  }
  for (std::size_t k = 3; k <= 5; ++k)
    EXPECT_GE(std::stoi(refined[k][column(h, "dim_z")]), std::stoi(refined[k - 1][column(h, "dim_z")])) << k;
  EXPECT_GT(std::stoi(refined[4][column(h, "dim_z")]), std::stoi(plain[4][column(h, "dim_z")]));
  EXPECT_EQ(refined[2][column(h, "iterations")], plain[2][column(h, "iterations")]);  // before any refinement
  // After two refinements the solves take fewer iterations than on the first
  // solve's Z_D (with the directions unscaled they took more: 51–52 against 49–50).
  for (std::size_t k = 4; k <= 5; ++k)
    EXPECT_LT(std::stoi(refined[k][column(h, "iterations")]), std::stoi(plain[k][column(h, "iterations")])) << k;
  EXPECT_EQ(mapmaker({"check", "mc.yaml", "--set", "solver.refine_solves=1", "--set", "solver.coarse_space=a_priori"},
                     dir_)
                .status,
            2);
}

TEST_F(Cli, ASeriesFromANoiseOnlyPriorSolvesEveryRealisationTwoLevel) {
  // solver.series_prior: noise: Z_D from a noise-only prior solve made before
  // the series, so the first realisation is two-level too; the maps are
  // M_BD's, and a deeper prior (prior_tolerance) gives a larger Z_D.
  write_series_yaml(dir_ / "mc.yaml", 3, ", series_prior: noise");
  auto series = [&](const std::string& out, const std::string& set) {
    const auto t = mapmaker({"run", "mc.yaml", "--out", out, "--set", set}, dir_);
    EXPECT_EQ(t.status, 0) << t.output;
    return read_tsv(dir_ / out / "runs.tsv");
  };
  const auto shallow = series("shallow", "solver.prior_tolerance=1e-6");
  const auto deep = series("deep", "solver.prior_tolerance=1e-12");
  const auto bd = series("bd", "solver.preconditioner=bd");
  const auto first = series("first", "solver.series_prior=first_solve");
  ASSERT_EQ(deep.size(), 4u);
  const auto& h = deep[0];
  for (std::size_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(deep[k][column(h, "converged")], "true") << k;
    EXPECT_GT(std::stoi(deep[k][column(h, "dim_z")]), 0) << k;  // the first realisation too
    EXPECT_LT(std::stoi(deep[k][column(h, "iterations")]), std::stoi(bd[k][column(h, "iterations")])) << k;
    EXPECT_GT(std::stoi(deep[k][column(h, "dim_z")]), std::stoi(shallow[k][column(h, "dim_z")])) << k;
    for (const char* err : {"map_err_i_uk", "map_err_qu_uk"})
      EXPECT_NEAR(std::stod(deep[k][column(h, err)]), std::stod(bd[k][column(h, err)]),
                  1e-6 * std::stod(bd[k][column(h, err)]))
          << err << " " << k;
  }
  EXPECT_EQ(first[1][column(h, "dim_z")], "0");  // the first solve's own M_BD
  EXPECT_NE(deep[1][column(h, "spec_hash")], first[1][column(h, "spec_hash")]);
  const auto refused = mapmaker({"check", "mc.yaml", "--set", "solver.coarse_space=a_priori"}, dir_);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.output.find("solver.series_prior"), std::string::npos) << refused.output;
}

TEST_F(Cli, SpectrumStudyWritesExtremeEigenvaluesAndTheirPlot) {
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "sp", "--set", "output.spectrum_steps=60", "--set",
                           "sweep.noise.fknee_hz=[1.0]", "--set", "sweep.solver.preconditioner=[none, bd]"},
                          dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "sp" / "spectrum.png"));
  const auto sp = read_tsv(dir_ / "sp" / "spectrum.tsv");
  ASSERT_EQ(sp.size(), 1u + 2 * 40);  // 20 smallest and 20 largest for each of two runs
  const auto runs = read_tsv(dir_ / "sp" / "runs.tsv");
  const auto& h = runs[0];
  const auto kcol = static_cast<std::size_t>(std::find(h.begin(), h.end(), "kappa") - h.begin());
  const double k_none = std::stod(runs[1][kcol]), k_bd = std::stod(runs[2][kcol]);
  EXPECT_GT(k_none, 1.0);
  EXPECT_GT(k_bd, 1.0);
  // Each run's smallest value is below its largest, and κ is their ratio.
  double lo = 0, hi = 0;
  for (std::size_t i = 1; i < sp.size(); ++i)
    if (sp[i][0] == "2" && sp[i][2] == "1") (sp[i][1] == "smallest" ? lo : hi) = std::stod(sp[i][3]);
  EXPECT_LT(lo, hi);
  EXPECT_NEAR(k_bd, hi / lo, 1e-6 * k_bd);
}

TEST_F(Cli, SizesModeCountsPixelsAndSamplesWithoutSolving) {
  std::ofstream(dir_ / "sizes.yaml") << "name: sizes\nmode: sizes\nscan: {nside: 64}\n"
                                        "sweep:\n  scan.type: [grid, small_circles, big_circles]\n";
  const auto r = mapmaker({"run", "sizes.yaml", "--out", "sz"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto t = read_tsv(dir_ / "sz" / "table1.tsv");
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[1][1], "1");
  EXPECT_EQ(t[2][1], "2");
  EXPECT_EQ(t[3][1], "3");
  EXPECT_EQ(t[1][8], "7762");  // the paper's figure beside ours
  EXPECT_EQ(t[3][5], "64");    // big circles: one interval per circle
  for (std::size_t i = 1; i < 4; ++i) EXPECT_GT(std::stoul(t[i][6]), 100u);
  EXPECT_FALSE(fs::exists(dir_ / "sz" / "runs.tsv"));
}

TEST_F(Cli, InputsModeWritesReadableHitMapsTheSkyAndNoiseRows) {
  std::ofstream(dir_ / "in.yaml") << "name: in\nmode: inputs\n"
                                     "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                     "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                     "noise: {fknee_hz: [0.5, 2.0]}\nsolver: {lambda_t: 64}\n";
  const auto r = mapmaker({"run", "in.yaml", "--out", "in"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"run1_hits.png", "sky_i.png", "ninv_rows.png"}) EXPECT_TRUE(fs::exists(dir_ / "in" / f)) << f;
  // The hit map reads back through HEALPix C++ and holds every sample once.
  Healpix_Map<double> hits;
  read_Healpix_map_from_fits((dir_ / "in" / "run1_hits.fits").string(), hits);
  EXPECT_EQ(hits.Nside(), 32);
  double total = 0;
  for (int p = 0; p < hits.Npix(); ++p)
    if (hits[p] > -1e30) total += hits[p];
  EXPECT_DOUBLE_EQ(total, 24.0 * 2 * 1000);
  Healpix_Map<double> u;
  read_Healpix_map_from_fits((dir_ / "in" / "sky.fits").string(), u, 3);  // I, Q, U columns
  EXPECT_EQ(u.Nside(), 32);
  // One row per listed knee frequency, lags 1 … λ.
  EXPECT_EQ(read_tsv(dir_ / "in" / "ninv_rows.tsv").size(), 1u + 2 * 64);
}

TEST_F(Cli, SolvedMapsAreWrittenAsHealpixFitsWithUnseenOutside) {
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "maps", "--set", "output.maps=true", "--set",
                           "sweep.noise.fknee_hz=[1.0]"},
                          dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("map: maps/run1_map.fits"), std::string::npos) << r.output;  // its path is printed
  Healpix_Map<double> i, u;
  read_Healpix_map_from_fits((dir_ / "maps" / "run1_map.fits").string(), i, 1);
  read_Healpix_map_from_fits((dir_ / "maps" / "run1_map.fits").string(), u, 3);
  EXPECT_EQ(i.Nside(), 32);
  const auto runs = read_tsv(dir_ / "maps" / "runs.tsv");
  const auto pcol = static_cast<std::size_t>(std::find(runs[0].begin(), runs[0].end(), "pixels") - runs[0].begin());
  int seen = 0;
  for (int p = 0; p < i.Npix(); ++p)
    if (i[p] > -1e30) {
      ++seen;
      EXPECT_LT(std::abs(i[p]), 1e-2);  // K_CMB: CMB plus a noise-driven offset, far below 10 mK
      EXPECT_GT(u[p], -1e30);           // Q and U solved on the same pixels
    }
  EXPECT_EQ(seen, std::stoi(runs[1][pcol]));
  fitshandle f;
  f.open((dir_ / "maps" / "run1_map.fits").string());
  f.goto_hdu(2);
  std::string unit;
  f.get_key("TUNIT1", unit);
  EXPECT_EQ(unit, "K_CMB");
}

// output.products: the map's file gains HITS, RCOND, the white-noise
// covariance and the binned map as columns. With white noise (f_knee 0) N⁻¹
// is diagonal, so the GLS map is the binned map; the hits add up to the
// samples that have a pixel; a pixel's II is 1/(c_0 hits) for I.
TEST_F(Cli, MapProductsAreColumnsBesideTheMap) {
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "prod", "--set", "output.products=true", "--set",
                           "sweep.noise.fknee_hz=[0.0]", "--set", "solver.tolerance=1e-12", "--set",
                           "solver.max_iterations=3000"},
                          dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string path = (dir_ / "prod" / "run1_map.fits").string();
  fitshandle f;
  f.open(path);
  f.goto_hdu(2);
  ASSERT_EQ(f.ncols(), 14);
  std::string name, unit;
  f.get_key("TTYPE4", name);
  EXPECT_EQ(name, "HITS");
  f.get_key("TTYPE12", name);
  EXPECT_EQ(name, "BINNED_I");
  f.get_key("TUNIT6", unit);
  EXPECT_EQ(unit, "K_CMB^2");
  auto column = [&](int c) {
    Healpix_Map<double> m;
    read_Healpix_map_from_fits(path, m, c);
    return m;
  };
  const Healpix_Map<double> i = column(1), q = column(2), hits = column(4), rcond = column(5), ii = column(6),
                            bi = column(12), bq = column(13);
  const auto runs = read_tsv(dir_ / "prod" / "runs.tsv");
  auto at = [&](const std::string& c) {
    return runs[1][static_cast<std::size_t>(std::find(runs[0].begin(), runs[0].end(), c) - runs[0].begin())];
  };
  double hit_sum = 0, worst = 0, scale = 0;
  for (int p = 0; p < i.Npix(); ++p) {
    if (!(i[p] > -1e30)) {
      EXPECT_FALSE(hits[p] > -1e30) << p;  // every product is UNSEEN outside the solved pixels
      continue;
    }
    hit_sum += hits[p];
    EXPECT_GT(rcond[p], 0.0);
    EXPECT_LE(rcond[p], 1.0);
    EXPECT_GT(ii[p], 0.0);
    worst = std::max({worst, std::abs(bi[p] - i[p]), std::abs(bq[p] - q[p])});
    scale = std::max(scale, std::abs(i[p]));
  }
  EXPECT_LE(hit_sum, std::stod(at("samples")));
  EXPECT_GT(hit_sum, 0.9 * std::stod(at("samples")));
  EXPECT_LT(worst, 1e-8 * scale) << "the binned map is the GLS map under white noise";
}

TEST_F(Cli, SolvedMapsAreDrawnBesideTheInputAndTheResidualOnlyWithPlots) {
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "maps", "--set", "output.maps=true", "--set",
                           "sweep.noise.fknee_hz=[1.0]"},
                          dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"run1_input_i.png", "run1_map_i.png", "run1_residual_i.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "maps" / f)) << f;
    EXPECT_NE(r.output.find(std::string("map plot: maps/") + f), std::string::npos) << r.output;
  }
  const auto q = mapmaker({"run", "tiny.yaml", "--out", "noplots", "--set", "output.maps=true", "--set",
                           "output.plots=false", "--set", "sweep.noise.fknee_hz=[1.0]"},
                          dir_);
  ASSERT_EQ(q.status, 0) << q.output;
  EXPECT_TRUE(fs::exists(dir_ / "noplots" / "run1_map.fits"));
  EXPECT_FALSE(fs::exists(dir_ / "noplots" / "run1_map_i.png"));
}

TEST_F(Cli, CheckNamesAMistypedKeyAndExitsNonZero) {
  std::ofstream(dir_ / "bad.yaml") << "name: bad\nnoise: {fknee: 1}\n";
  const auto r = mapmaker({"check", "bad.yaml"}, dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.yaml: noise.fknee: unknown key"), std::string::npos) << r.output;
}

TEST_F(Cli, CheckListsTheRunsAndTheirMemoryWithoutRunning) {
  const auto r = mapmaker({"check", "tiny.yaml"}, dir_);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 runs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("noise.fknee_hz=1.0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("MiB"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

TEST_F(Cli, BadOverrideStopsBeforeAnyWork) {
  const auto r = mapmaker({"run", "tiny.yaml", "--set", "solver.tolerance=-1", "--out", "out"}, dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("solver.tolerance: must be > 0, got -1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// A beam of 1e6 arcmin gave a NaN sky, reported as a NaN TOD sample, and with
// every run failed gnuplot's error on the empty plot hid it (issue 31).
TEST_F(Cli, ANonFiniteSkyNamesItsKeysAndAllRunsFailedDrawNoEmptyPlot) {
  if (!mm::plots::gnuplot_available()) GTEST_SKIP() << "gnuplot not found";
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "output.plots=true", "--set",
                           "sky.fwhm_arcmin=1e6"},
                          dir_);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("the simulated sky's"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("check sky.fwhm_arcmin (1e+06)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no convergence plot"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("gnuplot failed"), std::string::npos) << r.output;
  // A noise level whose inverse overflows the solver's inner products was a
  // NaN breakdown after 0 iterations; a knee of 1e300 Hz "c_0 = 0 must be > 0".
  for (const char* set : {"noise.sigma2_k2=1e-300", "noise.fknee_hz=1e300"}) {
    const auto n = mapmaker({"run", "tiny.yaml", "--out", "noise", "--set", "output.plots=false", "--set", "sweep=",
                             "--set", set},
                            dir_);
    EXPECT_EQ(n.status, 4) << n.output;
    EXPECT_NE(n.output.find("the inverse noise row is not usable"), std::string::npos) << n.output;
    EXPECT_NE(n.output.find(std::string(set).substr(0, std::string(set).find('=')) + " = 1e"), std::string::npos)
        << n.output;
  }
}

TEST_F(Cli, AFailedRunIsRecordedAsItsOutcomeAndTheSweepGoesOn) {
  // An FFTW wisdom file that is not wisdom is found only when the run builds
  // its FFT plans: the sweep's second point fails, the others are solved.
  std::ofstream(dir_ / "bad.w") << "not wisdom\n";
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "output.plots=false", "--set",
                           "sweep.solver.fft_wisdom=[a.w, bad.w, c.w]"},
                          dir_);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("2 runs failed"), std::string::npos) << r.output;
  const auto rows = read_tsv(dir_ / "out" / "runs.tsv");
  ASSERT_EQ(rows.size(), 7u);  // 2 knee frequencies (the slower key) × 3 files
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const bool bad = i == 2 || i == 5;
    EXPECT_EQ(rows[i][column(rows[0], "reason")], bad ? "error" : "converged") << "row " << i;
    if (bad) {
      EXPECT_NE(rows[i][column(rows[0], "detail")].find("bad.w is not FFTW wisdom"), std::string::npos);
    }
  }
}

// A C_ell table that no sky can be drawn from is refused by `check` and
// every other command before anything runs (issue 31: a table of comments or
// of binary passed), naming sky.lmax for a good table that stops short.
TEST_F(Cli, AnUnusableClTableIsRefusedBeforeAnythingRuns) {
  std::ofstream(dir_ / "comments.dat") << "# L TT EE BB TE\n# nothing else\n";
  std::ofstream(dir_ / "binary.dat", std::ios::binary) << std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10) << "\n";
  std::ofstream(dir_ / "negative.dat") << "2 -1 1 1 0\n3 1 1 1 0\n";
  const std::pair<const char*, const char*> cases[] = {
      {"comments.dat", "sky.cl_file: not a usable C_ℓ table: comments.dat: table stops at L = 0, lmax 64 asked"},
      {"binary.dat", "sky.cl_file: not a usable C_ℓ table: binary.dat:1: expected 5 columns L TT EE BB TE"},
      {"negative.dat", "negative.dat:1: D_ell TT = -1.000000 at L = 2: must be finite and >= 0"}};
  for (const auto& [file, message] : cases) {
    for (const char* command : {"check", "run"}) {
      const auto r = mapmaker({command, "tiny.yaml", "--set", std::string("sky.cl_file=") + file}, dir_);
      EXPECT_EQ(r.status, 2) << command << " " << file << ": " << r.output;
      EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    }
  }
  const auto r = mapmaker({"check", "tiny.yaml", "--set", "sky.lmax=7000"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sky.lmax: beyond the C_ℓ table: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("table stops at L = 6900, lmax 7000 asked"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "results")) << "run wrote results";
}

// A self-referencing alias was a stack overflow (SIGSEGV), and nested aliases
// (a "billion laughs") took minutes and gigabytes before any check (issue 31).
// An alias that only reuses a section still works.
TEST_F(Cli, ACyclicAliasOrAnAliasBombIsRefusedAndAPlainAliasWorks) {
  std::ofstream(dir_ / "cycle.yaml") << "name: d\nx: &x [*x]\n";
  auto r = mapmaker({"check", "cycle.yaml"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cycle.yaml: x: line 2: an alias refers to a list or mapping that contains it (a cycle)"),
            std::string::npos)
      << r.output;
  std::ofstream bomb(dir_ / "bomb.yaml");
  bomb << "name: d\na0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 9; ++i) {
    bomb << "a" << i << ": &a" << i << " [";
    for (int k = 0; k < 10; ++k) bomb << (k ? ", " : "") << "*a" << i - 1;
    bomb << "]\n";
  }
  bomb.close();
  r = mapmaker({"check", "bomb.yaml"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("with its aliases expanded the file holds more than 1000000 lists and mappings"),
            std::string::npos)
      << r.output;
  std::ofstream(dir_ / "alias.yaml") << "name: d\nscan: {nside: 32}\nsolver: &s {lambda_t: 128}\n"
                                        "sweep:\n  solver: [*s, {lambda_t: 256}]\n";
  r = mapmaker({"check", "alias.yaml"}, dir_);
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(Cli, AKeyGivenTwiceASecondDocumentOrADirectoryIsRefusedWithWhere) {
  std::ofstream(dir_ / "dup.yaml") << "name: d\nscan: {nside: 32}\nsolver:\n  lambda_t: 128\n  lambda_t: 256\n";
  auto r = mapmaker({"check", "dup.yaml"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dup.yaml: solver.lambda_t: given twice, on lines 4 and 5"), std::string::npos) << r.output;
  std::ofstream(dir_ / "two.yaml") << "name: d\n---\nname: e\n";
  r = mapmaker({"run", "two.yaml"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("two.yaml: 2 YAML documents"), std::string::npos) << r.output;
  fs::create_directories(dir_ / "folder.yaml");
  r = mapmaker({"check", "folder.yaml"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("folder.yaml: is a directory"), std::string::npos) << r.output;
}

TEST_F(Cli, AnEmptyOutAnUnusableClTableAndAnOutOfRangeIntegerAreNamed) {
  auto r = mapmaker({"run", "tiny.yaml", "--out", ""}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out needs a folder, got an empty one"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  // A file as --out, or on its path: a usage error every process sees alike
  // (under mpirun it ended in MPI_ABORT from the first to fail, issue 31).
  std::ofstream(dir_ / "afile") << "x";
  r = mapmaker({"run", "tiny.yaml", "--out", "afile"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out afile: is a file, not a folder"), std::string::npos) << r.output;
  r = mapmaker({"export", "tiny.yaml", "--out", "afile/sub"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out afile/sub: afile is a file, not a folder"), std::string::npos) << r.output;
  std::ofstream(dir_ / "empty.dat").close();
  fs::create_directories(dir_ / "cl_dir");
  for (const char* bad : {"empty.dat", "cl_dir"}) {
    r = mapmaker({"check", "tiny.yaml", "--set", std::string("sky.cl_file=") + bad}, dir_);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(std::string("sky.cl_file: ") + (bad[0] == 'e' ? "empty file" : "not a regular file")),
              std::string::npos)
        << r.output;
  }
  r = mapmaker({"check", "tiny.yaml", "--set", "solver.max_iterations=99999999999"}, dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("solver.max_iterations: must be an integer from 1 to 2147483647, got 99999999999"),
            std::string::npos)
      << r.output;
}

TEST_F(Cli, AnErrorOnOneProcessEndsWithItsMessageAndNoMpiAbortBanner) {
  // export has no per-run recording: an unwritable folder ends it (exit 1).
  const auto r = mapmaker({"export", "tiny.yaml", "--set", "sweep.noise.fknee_hz=[1.0]", "--out", "/proc/none"}, dir_);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("mapmaker: error: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("MPI_ABORT"), std::string::npos) << r.output;
}

TEST_F(Cli, ManyExcludedPixelsAreWarnedWithTheirShareAndTheLikelyCause) {
  // The medium polariser on a grid of 2 passes: no line is retraced, so the
  // pixels crossed by one line of each orientation see two angles.
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "scan.polariser=medium", "--set",
                           "sweep.noise.fknee_hz=[1.0]", "--set", "output.plots=false"},
                          dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning run 1: excluded "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" %, rcond < 0.001): they are seen at too few polariser angles"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("tracks retraced fewer than 3 times under the medium polariser"), std::string::npos)
      << r.output;
}

TEST_F(Cli, ASingularBlockKeptByRcondThresholdZeroIsNamedByItsHealpixIndexAndTheKey) {
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "scan.polariser=medium", "--set",
                           "solver.rcond_threshold=0", "--set", "sweep.noise.fknee_hz=[1.0]", "--set",
                           "output.plots=false"},
                          dir_);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("simulated data: HEALPix pixel "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(RING, nside 32, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("has a singular I, Q, U block"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("solver.rcond_threshold = 0 keeps it"), std::string::npos) << r.output;
}

// A scan too large to walk (issue 31: a 4e10-sample grid ran out of memory
// generating its one interval's pointing) is listed at once, its exclusions
// "not counted" and said why; the memory guard then refuses it as usual.
TEST_F(Cli, CheckListsAScanTooLargeToWalkWithoutCountingIt) {
  const auto r = mapmaker({"check", "tiny.yaml", "--set", "sweep=", "--set", "scan.grid.passes=100000",
                           "--set", "scan.grid.lines=400"},
                          dir_);
  EXPECT_EQ(r.status, 1) << r.output;  // the memory guard's refusal, after the table
  EXPECT_NE(r.output.find("not counted"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exclusions not counted: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("more than check walks (1e+09 in all, 1e+08 an interval)"), std::string::npos) << r.output;
}

TEST_F(Cli, CheckCountsTheExcludedPixelsAsTheRunDoes) {
  const std::vector<std::string> sets{"--set", "scan.polariser=medium", "--set", "sweep.noise.fknee_hz=[1.0]",
                                      "--set", "output.plots=false"};
  std::vector<std::string> check{"check", "tiny.yaml"}, run{"run", "tiny.yaml", "--out", "out"};
  check.insert(check.end(), sets.begin(), sets.end());
  run.insert(run.end(), sets.begin(), sets.end());
  const auto c = mapmaker(check, dir_);
  ASSERT_EQ(c.status, 0) << c.output;
  const auto r = mapmaker(run, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = read_tsv(dir_ / "out" / "runs.tsv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& head = rows[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const std::string excluded = rows[1][col("excluded_pixels")];
  const long observed = std::stol(rows[1][col("pixels")]) + std::stol(excluded);
  ASSERT_GT(std::stol(excluded), 0);
  // Run 1's row of the table: run, scan, polariser, samples, pixels, excluded (share), ….
  std::istringstream lines(c.output);
  std::vector<std::string> cells;
  for (std::string line; std::getline(lines, line) && cells.empty();)
    if (line.rfind("1 ", 0) == 0) {
      std::istringstream row(line);
      for (std::string cell; row >> cell;) cells.push_back(cell);
    }
  ASSERT_GE(cells.size(), 6u) << c.output;
  EXPECT_EQ(cells[4], std::to_string(observed)) << c.output;
  EXPECT_EQ(cells[5], excluded) << c.output;
  EXPECT_NE(c.output.find("warning run 1: excluded " + excluded + " of " + std::to_string(observed)), std::string::npos)
      << c.output;
}

TEST_F(Cli, ALongSolveLogsItsProgressWhenStderrIsNotATerminal) {
  // The period is 30 s; the test hook makes it 0, a line per iteration.
  ::setenv("MAPMAKER_PROGRESS_PERIOD_S", "0", 1);
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "output.plots=false", "--set",
                           "sweep.noise.fknee_hz=[1.0]"},
                          dir_);
  ::unsetenv("MAPMAKER_PROGRESS_PERIOD_S");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("run 1/1 (noise.fknee_hz=1.0): iteration 5 of at most 1000, residual "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" elapsed, about "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\033[K"), std::string::npos);  // no terminal control codes in a log
}

TEST_F(Cli, AnAPosterioriSpaceWithNoRitzValueFallsBackToMbdAndSaysSo) {
  // White noise: M_BD A = I, every Ritz value is 1, nothing below eps_tol.
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "output.plots=false", "--set",
                           "solver.preconditioner=two_level", "--set", "solver.coarse_space=a_posteriori", "--set",
                           "sweep.noise.fknee_hz=[0, 1]"},
                          dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fell back to M_BD"), std::string::npos) << r.output;
  const auto rows = read_tsv(dir_ / "out" / "runs.tsv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][column(rows[0], "dim_z")], "0");
  EXPECT_EQ(rows[1][column(rows[0], "converged")], "true");
  EXPECT_NE(rows[1][column(rows[0], "detail")].find("no Ritz value below solver.eps_tol"), std::string::npos);
  EXPECT_NE(rows[2][column(rows[0], "dim_z")], "0");  // the 1/f point deflates
  EXPECT_EQ(rows[2][column(rows[0], "detail")], "-");
}

TEST_F(Cli, ASolveThatDoesNotConvergeIsRecordedWarnedAndFailsOnlyUnderStrict) {
  const std::vector<std::string> args{"run", "tiny.yaml", "--set", "solver.max_iterations=3", "--set",
                                      "sweep.noise.fknee_hz=[1.0]", "--set", "output.plots=false"};
  auto with = [&](std::vector<std::string> extra) {
    auto a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto lax = mapmaker(with({"--out", "lax"}), dir_);
  ASSERT_EQ(lax.status, 0) << lax.output;
  const auto rows = read_tsv(dir_ / "lax" / "runs.tsv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][column(rows[0], "converged")], "false");
  EXPECT_EQ(rows[1][column(rows[0], "reason")], "max_iterations");
  EXPECT_EQ(rows[1][column(rows[0], "iterations")], "3");
  EXPECT_NE(lax.output.find("run 1 (noise.fknee_hz=1.0) did not converge: max_iterations"), std::string::npos)
      << lax.output;
  const auto strict = mapmaker(with({"--out", "strict", "--strict"}), dir_);
  EXPECT_EQ(strict.status, 3) << strict.output;
  EXPECT_NE(strict.output.find("--strict: 1 solve did not converge"), std::string::npos) << strict.output;
  // Failing comes after the tables: they are there, final, for the post-mortem.
  EXPECT_EQ(read_tsv(dir_ / "strict" / "runs.tsv").size(), 2u);
  EXPECT_FALSE(fs::exists(dir_ / "strict" / "runs.tsv.partial"));
  // A converging sweep passes --strict.
  EXPECT_EQ(mapmaker({"run", "tiny.yaml", "--out", "ok", "--strict", "--set", "output.plots=false"}, dir_).status, 0);
}

TEST_F(Cli, RunAndCheckRefuseARunAboveTheMemoryLimitUnlessForced) {
  const auto c = mapmaker({"check", "tiny.yaml", "--memory-limit", "0.001"}, dir_);
  EXPECT_EQ(c.status, 1) << c.output;
  EXPECT_NE(c.output.find("mapmaker: error: run 1 (noise.fknee_hz=0.5) needs about"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("1.0 MiB available (--memory-limit)"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("2 runs"), std::string::npos) << c.output;  // the listing still comes first
  EXPECT_EQ(mapmaker({"check", "tiny.yaml", "--memory-limit", "0.001", "--force"}, dir_).status, 0);
  EXPECT_EQ(mapmaker({"check", "tiny.yaml"}, dir_).status, 0);  // the machine's own MemAvailable
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "big", "--memory-limit=0.001"}, dir_);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "big"));  // refused before anything is made
  const auto bad = mapmaker({"check", "tiny.yaml", "--memory-limit", "lots"}, dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--memory-limit = lots: expected a positive number of GiB"), std::string::npos)
      << bad.output;
}

// Titles go into gnuplot scripts as single-quoted strings, and gnuplot is
// started without a shell: quotes, backquotes and $(…) in a description run nothing.
TEST_F(Cli, ADescriptionFullOfShellAndGnuplotSyntaxIsOnlyText) {
  std::ofstream(dir_ / "evil.yaml") << "name: evil\ndescription: \"it's `touch pwned1` $(touch pwned2) '; "
                                       "system('touch pwned3'); print '\"\n"
                                       "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                       "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                       "solver: {lambda_t: 128}\n";
  const auto r = mapmaker({"run", "evil.yaml", "--out", "evil"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "evil" / "convergence.png"));
  for (const auto& e : fs::recursive_directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find("pwned"), std::string::npos) << e.path();
  EXPECT_NE(slurp(dir_ / "evil" / "convergence.gp").find("set title 'evil: it''s `touch pwned1`"), std::string::npos);
}

TEST_F(Cli, HelpAndVersionAnswerWithoutAFile) {
  const auto v = mapmaker({"--version"}, dir_);
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.output.rfind("mapmaker ", 0), 0u) << v.output;
  const auto h = mapmaker({"run", "--help"}, dir_);
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.output.find("--set key.path=value"), std::string::npos);
  for (const char* opt : {"--resume", "--reuse DIR", "--strict", "--memory-limit GiB", "--force"})
    EXPECT_NE(h.output.find(opt), std::string::npos) << opt;
  const auto c = mapmaker({"check", "--help"}, dir_);
  EXPECT_NE(c.output.find("runs nothing"), std::string::npos) << c.output;
  const auto u = mapmaker({"frobnicate"}, dir_);
  EXPECT_EQ(u.status, 2);
  EXPECT_NE(u.output.find("unknown command frobnicate"), std::string::npos);
  EXPECT_EQ(mapmaker({"--log-level", "loud", "check", "tiny.yaml"}, dir_).status, 2);
}

}  // namespace
