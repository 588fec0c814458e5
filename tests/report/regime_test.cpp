// The regime map's report (docs/regime.md): points grouped from a study's
// runs, the physical variables of each point, gains at a common residual
// level, break-even counts, and the tests of which variable governs the gain.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "report/regime_analysis.hpp"
#include "report/regime_citation.hpp"
#include "report/regime_points.hpp"
#include "report/regime_report.hpp"

namespace mm::report {
namespace {
namespace fs = std::filesystem;

TEST(RegimeAnalysis, AQuadraticIsFittedExactlyAndNoiseLowersR2) {
  const std::vector<double> x{0, 1, 2, 3, 4, 5};
  std::vector<double> y;
  for (double v : x) y.push_back(1 - 2 * v + 0.5 * v * v);
  EXPECT_NEAR(quadratic_r2(x, y), 1.0, 1e-12);
  // Alternating ±1 around a constant: no quadratic explains it.
  const std::vector<double> zigzag{1, -1, 1, -1, 1, -1};
  EXPECT_LT(quadratic_r2(x, zigzag), 0.2);
  EXPECT_TRUE(std::isnan(quadratic_r2({0, 1, 2}, {0, 1, 4})));  // under 4 points
  EXPECT_TRUE(std::isnan(quadratic_r2(x, {2, 2, 2, 2, 2, 2}))); // no spread to explain
}

// A fake regime study: rate series at 1°/s (10, 20, 40 Hz) and speed series
// at 20 Hz (2, 1, 0.5°/s), f_knee 1 and 4 Hz, one polariser. M_BD takes
// 100 iterations × f_knee; the two-level run's gain is 2 × (pixels per knee
// period)^(−1/4), so pixels per knee governs and s does not.
struct FakeStudy {
  fs::path root = fs::temp_directory_path() / ("mapmaker_regime_test_" + std::to_string(::getpid()));
  fs::path dir = root / "regime_grid";
  FakeStudy() {
    fs::create_directories(dir);
    std::ofstream spec(dir / "spec.yaml");
    spec << "name: regime_grid\nscan: {type: grid, nside: 256}\n";
    std::ofstream runs(dir / "runs.tsv");
    runs << "run\tscan\tpolariser\tpreconditioner\tcoarse_space\tlabel\tdim_z\tintervals\tlambda_t\titerations\t"
            "converged\tfknee_hz\tsamples\tmap_err_i_uk\tmap_err_qu_uk\tsetup_s\tcoarse_setup_s\tsolve_s\titer_s\t"
            "depoint_ms\tnoise_ms\tpoint_ms\treduce_ms\tprecond_ms\n";
    std::ofstream hist(dir / "history.tsv");
    hist << "run\titer\trel_residual\n";
    const double pixel = std::sqrt(4 * M_PI / (12.0 * 256 * 256)) * 180 / M_PI;
    const double pairs[][2] = {{10, 1}, {20, 1}, {40, 1}, {20, 2}, {20, 0.5}};
    int run = 0;
    for (const auto& rv : pairs)
      for (double f : {1.0, 4.0}) {
        const int bd = static_cast<int>(100 * f);
        const double knee = rv[1] / (f * pixel);
        const int two = static_cast<int>(std::lround(bd / (2 * std::pow(knee, -0.25))));
        const std::string point = "scan.sample_rate_hz=" + fmt(rv[0]) + " scan.scan_speed_deg_s=" + fmt(rv[1]) +
                                  " noise.fknee_hz=" + fmt(f);
        row(runs, hist, ++run, "bd", "none", 0, f, point + " solver={preconditioner: bd}", bd, 0.1, 0.01);
        row(runs, hist, ++run, "two_level", "a_posteriori", 12, f,
            point + " solver={preconditioner: two_level, coarse_space: a_posteriori}", two, 1.1, 0.011);
      }
  }
  ~FakeStudy() { fs::remove_all(root); }
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  // Converges to 1e-6 in exactly `its` iterations (a geometric history).
  static void row(std::ofstream& runs, std::ofstream& hist, int run, const std::string& pre, const std::string& coarse,
                  int dim_z, double f, const std::string& label, int its, double setup, double iter_s) {
    runs << run << "\tgrid\tfast\t" << pre << "\t" << coarse << "\t" << label << "\t" << dim_z << "\t1\t8192\t" << its
         << "\ttrue\t" << f << "\t1e5\t1\t1\t" << setup << "\t0\t1\t" << iter_s << "\t0\t0\t0\t0\t0\n";
    for (int i = 0; i <= its; ++i) hist << run << "\t" << i << "\t" << std::pow(10.0, -6.0 * i / its) * (i < its ? 1.5 : 1) << "\n";
  }
};

TEST(RegimePoints, RunsAreGroupedByTheirLabelWithTheirPhysicalVariables) {
  FakeStudy f;
  const RegimeStudy st = read_regime_study(f.dir.string());
  ASSERT_EQ(st.points.size(), 10u);
  EXPECT_EQ(st.nside, 256);
  EXPECT_NEAR(st.pixel_deg, 0.2290, 1e-4);
  const RegimePoint& p = st.points[2];  // 20 Hz, 1°/s, f_knee 1 Hz
  EXPECT_DOUBLE_EQ(p.rate_hz, 20);
  EXPECT_DOUBLE_EQ(p.speed_deg_s, 1);
  EXPECT_DOUBLE_EQ(p.fknee_hz, 1);
  EXPECT_NEAR(p.samples_per_crossing, 0.2290 * 20, 1e-3);
  EXPECT_NEAR(p.knee_pixels, 1 / 0.2290, 1e-2);
  EXPECT_DOUBLE_EQ(p.knee_samples, 20);
  ASSERT_EQ(p.outcomes.count("a_posteriori"), 1u);
  const Outcome& o = p.outcomes.at("a_posteriori");
  EXPECT_DOUBLE_EQ(o.level, 1e-6);
  EXPECT_EQ(o.bd_iterations, 100);
  EXPECT_NEAR(o.iteration_gain, 100.0 / o.iterations, 1e-12);
  // Time: set-up + iter_s × iterations, each side.
  EXPECT_NEAR(o.bd_time_s, 0.1 + 0.01 * 100, 1e-12);
  EXPECT_NEAR(o.time_s, 1.1 + 0.011 * o.iterations, 1e-12);
  // One more second of set-up, paid back by the time saved per solve.
  EXPECT_NEAR(o.break_even_solves, 1.0 / (0.01 * 100 - 0.011 * o.iterations), 1e-9);
}

TEST(RegimeAnalysis, TheVariableThatMadeTheGainExplainsItAndEqualCrossingsAgreeOnlyIfItIsS) {
  FakeStudy f;
  const RegimeStudy st = read_regime_study(f.dir.string());
  const double knee = explained_fraction(st.points, "fast", "a_posteriori", "knee_pixels", false);
  const double s = explained_fraction(st.points, "fast", "a_posteriori", "samples_per_crossing", false);
  EXPECT_GT(knee, 0.98);  // up to the rounding of the iteration counts
  EXPECT_LT(s, knee - 0.2);
  // s = 0.229 × 10 is reached by (10 Hz, 1°/s) and (20, 2), s = 0.229 × 40 by
  // (40, 1) and (20, 0.5): two pairs per f_knee, each a factor 2 apart in
  // pixels per knee, so their gains differ by 2^(1/4).
  const EqualCrossingTest t = equal_crossing_test(st.points, "a_posteriori");
  EXPECT_EQ(t.pairs, 4);
  EXPECT_NEAR(t.median_pair_ratio, std::pow(2.0, 0.25), 0.02);
  // Along the rate series the speed is fixed, so the gain does not move.
  EXPECT_NEAR(t.median_along_s, 1.0, 0.02);
  // Gain ≥ 1.5 where pixels per knee ≤ (2 / 1.5)^4 = 3.16: the five points at
  // f_knee 4 Hz (0.55 … 2.2 pixels) and 0.5°/s at 1 Hz (2.2 pixels).
  const auto reach = points_reaching(st.points, "a_posteriori", 1.5);
  EXPECT_EQ(reach.size(), 6u);
}

TEST(RegimeCitation, TheNearestPointInKneeThenRateAndSpeedIsCited) {
  FakeStudy f;
  // 20 Hz at 0.55°/s, f_knee 1.2 Hz: nearest is f_knee 1 Hz, then (20 Hz, 0.5°/s).
  const std::string cite = regime_citation(f.root.string(), RegimeQuery{"regime_grid", "fast", 20, 0.55, 1.2}, 1.5);
  EXPECT_NE(cite.find("fast polariser, 20.0 Hz at 0.50°/s"), std::string::npos) << cite;
  EXPECT_NE(cite.find("f_knee = 1.00 Hz"), std::string::npos) << cite;
  EXPECT_NE(cite.find("over the map's 10 points of this scan"), std::string::npos) << cite;
  EXPECT_NE(cite.find("and 6 reach 1.50×"), std::string::npos) << cite;
  // A map not run is linked, and said not to be cited with numbers.
  const std::string none = regime_citation(f.root.string(), RegimeQuery{"regime_small_circles", "fast", 20, 0.5, 1}, 1.5);
  EXPECT_NE(none.find("[regime.md](regime.md)"), std::string::npos) << none;
  EXPECT_NE(none.find("results/regime_small_circles/, were not in this report's results folder"), std::string::npos);
}

TEST(RegimeReport, AStudyNotRunIsSaidAndARunOneIsTabled) {
  FakeStudy f;
  RegimeReportContext ctx;
  ctx.command = "scripts/reproduce.sh --regime";
  ctx.figures_dir = (f.root / "figures").string();
  ctx.figures_rel = "figures";
  const std::string md = render_regime_report(f.root.string(), ctx);
  EXPECT_NE(md.find("## Grid (case 1's geometry)"), std::string::npos);
  EXPECT_NE(md.find("10 points (grid, nside 256"), std::string::npos);
  EXPECT_NE(md.find("Not run yet"), std::string::npos);  // the circle studies
  EXPECT_NE(md.find("pixels per knee period, speed / (f_knee · θ_pix)"), std::string::npos);
}

}  // namespace
}  // namespace mm::report
