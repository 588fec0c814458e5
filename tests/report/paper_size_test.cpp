// The paper-size profile's report: residual levels, plateaus, and claims whose
// verdict comes from the paper-size runs beside the scaled measurement.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fake_histories.hpp"
#include "report/markdown.hpp"
#include "report/paper_size_sections.hpp"
#include "report/residual_levels.hpp"
#include "report/run_times.hpp"

namespace mm::report {
namespace {
namespace fs = std::filesystem;

TEST(ResidualLevels, FirstBelowIsTheFirstIterationAtOrUnderTheLevel) {
  const std::vector<double> h{1, 0.1, 0.01, 1e-3, 1e-3, 1e-4};
  EXPECT_EQ(first_below(h, 1e-2), 2);
  EXPECT_EQ(first_below(h, 1e-3), 3);
  EXPECT_EQ(first_below(h, 1e-5), -1);
  EXPECT_DOUBLE_EQ(deepest_common_level({&h}), 1e-4);
  const std::vector<double> shallow{1, 0.5, 2e-4};
  EXPECT_DOUBLE_EQ(deepest_common_level({&h, &shallow}), 1e-3);
  EXPECT_DOUBLE_EQ(deepest_common_level({&shallow, &shallow}), 1e-3);
  const std::vector<double> none{1, 0.9};
  EXPECT_DOUBLE_EQ(deepest_common_level({&h, &none}), 0.0);
}

TEST(ResidualLevels, TheLongestPlateauIsTheLongestStretchWithoutAHalving) {
  // Falls 10× per iteration, sits near 1e-3 for 50 iterations, then falls again.
  std::vector<double> h{1, 0.1, 0.01, 1e-3};
  for (int i = 0; i < 50; ++i) h.push_back(1e-3 * (1 - 0.005 * i));
  for (int i = 0; i < 5; ++i) h.push_back(h.back() / 10);
  const Plateau p = longest_plateau(h);
  EXPECT_EQ(p.start, 3);
  EXPECT_EQ(p.length, 51);  // iteration 54 is the first under 5e-4
  EXPECT_DOUBLE_EQ(p.level, 1e-3);
  EXPECT_FALSE(p.open);
  EXPECT_EQ(describe(p), "1.0e-03 from iteration 3 for 51 iterations");
  // A run that stops on its plateau says so.
  const std::vector<double> stuck{1, 0.1, 0.09, 0.08, 0.07, 0.06};
  const Plateau q = longest_plateau(stuck);
  EXPECT_EQ(q.start, 1);
  EXPECT_TRUE(q.open);
  EXPECT_NE(describe(q).find("still on it at the stop"), std::string::npos);
}

// A results folder holding a fake fig3_paper_size study.
struct Results {
  fs::path root = fs::temp_directory_path() / ("mapmaker_paper_size_test_" + std::to_string(::getpid()));
  Results() { fs::create_directories(root / "fig3_paper_size"); }
  ~Results() { fs::remove_all(root); }
};

using test::geometric;

// Writes a study of big-circle runs (medium polariser, 32 intervals): each
// run's preconditioner, coarse space, dim Z, ε_tol, Arnoldi steps and history.
struct FakeRun {
  const char* preconditioner;
  const char* coarse_space;
  int dim_z;
  double eps_tol, steps;
  std::vector<double> history;
};
void write_study(const fs::path& dir, const std::vector<FakeRun>& runs) {
  fs::create_directories(dir);
  std::ofstream t(dir / "runs.tsv");
  t << "run\tscan\tpolariser\tpreconditioner\tcoarse_space\tlabel\tdim_z\teps_tol\tintervals\tlambda_t\t"
       "iterations\tconverged\tfknee_hz\tsamples\tmap_err_i_uk\tmap_err_qu_uk\tsetup_s\tcoarse_setup_s\tsolve_s\t"
       "iter_s\tdepoint_ms\tnoise_ms\tpoint_ms\treduce_ms\tprecond_ms\tritz_values\tpeak_rss_mib\testimate_mib\t"
       "ritz_residuals\tsetup_a_products\n";
  std::ofstream h(dir / "history.tsv");
  h << "run\titer\trel_residual\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const FakeRun& r = runs[k];
    t << k + 1 << "\tbig_circles\tmedium\t" << r.preconditioner << "\t" << r.coarse_space << "\tx\t" << r.dim_z
      << "\t" << r.eps_tol << "\t32\t8192\t" << r.history.size() - 1 << "\tfalse\t0.5,1\t8e6\t1\t1\t14\t12\t80\t"
      << "0.05\t1\t1\t1\t0\t0\t3e-06,1e-05\t400\t420\t1e-06,2e-06\t" << r.steps << "\n";
    for (std::size_t i = 0; i < r.history.size(); ++i) h << k + 1 << "\t" << i << "\t" << r.history[i] << "\n";
  }
}

// fig3_krylov.yaml's runs become one sentence of the a posteriori claim's
// reason: per Arnoldi length and ε_tol, dim Z and the gain over M_BD at the
// deepest level both reached.
TEST(PaperSizeFig3, LongerArnoldiRunsAreReportedAsEvidencePerLengthAndTolerance) {
  Results r;
  write_study(r.root / "fig3_paper_size", {{"bd", "none", 0, 0, 0, geometric(2500, 500)},
                                           {"two_level", "a_posteriori", 90, 0.2, 500, geometric(2000, 400)}});
  write_study(r.root / "fig3_krylov_paper_size",
              {{"bd", "none", 0, 0, 0, geometric(1500, 500)},
               {"two_level", "a_posteriori", 40, 0.2, 250, geometric(1500, 450)},
               {"two_level", "a_posteriori", 300, 0.05, 1000, geometric(1000, 250)}});
  Section s;
  s.claims = {{"a priori: up to 2×", "", Verdict::not_reproduced, ""}, {"a posteriori: up to 3.5×", "", Verdict::not_reproduced, ""}};
  add_fig3_paper_size(s, r.root.string());
  const std::string& why = s.claims[1].reason;
  EXPECT_NE(why.find("Arnoldi runs of other lengths or ε_tol (`fig3_krylov.yaml`, K = 32"),
            std::string::npos)
      << why;
  // 1e-3 is the deepest level all three reach: M_BD at 1500, 250 steps at 1350, 1000 steps at 750.
  EXPECT_NE(why.find("250 steps at ε_tol 0.20: dim Z 40, 1.11× at 1e-3 (1500 / 1350), set-up 12 s, smallest Ritz value 3e-06"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("1000 steps at ε_tol 0.05: dim Z 300, 2.00× at 1e-3 (1500 / 750)"), std::string::npos) << why;
}

TEST(PaperSizeFig3, GainsAreTakenAtTheDeepestLevelBothReachedAndDecideTheVerdict) {
  Results r;
  // M_BD: a decade per 500 iterations, stops at 2500 (1e-5); a priori 2.5× as
  // fast per decade; a posteriori 1.25×.
  const std::vector<std::vector<double>> hs{geometric(2500, 500), geometric(1300, 200), geometric(2000, 400)};
  const char* kinds[][3] = {{"bd", "none", "0"}, {"two_level", "a_priori", "32"}, {"two_level", "a_posteriori", "90"}};
  std::ofstream runs(r.root / "fig3_paper_size" / "runs.tsv");
  runs << "run\tscan\tpolariser\tpreconditioner\tcoarse_space\tlabel\tdim_z\tintervals\tlambda_t\titerations\t"
          "converged\tfknee_hz\tsamples\tmap_err_i_uk\tmap_err_qu_uk\tsetup_s\tcoarse_setup_s\tsolve_s\titer_s\t"
          "depoint_ms\tnoise_ms\tpoint_ms\treduce_ms\tprecond_ms\tritz_values\tpeak_rss_mib\testimate_mib\t"
          "ritz_residuals\tsetup_a_products\n";
  std::ofstream hist(r.root / "fig3_paper_size" / "history.tsv");
  hist << "run\titer\trel_residual\n";
  for (int k = 0; k < 3; ++k) {
    const bool conv = hs[k].back() <= 1e-6;
    runs << k + 1 << "\tbig_circles\tmedium\t" << kinds[k][0] << "\t" << kinds[k][1] << "\tx\t" << kinds[k][2]
         << "\t32\t8192\t" << hs[k].size() - 1 << "\t" << (conv ? "true" : "false")
         << "\t0.5,1\t3.2e7\t1\t1\t10\t3\t400\t0.18\t1\t1\t1\t0\t0\t" << (k == 2 ? "4.5e-05,1.4e-04" : "-")
         << "\t2000\t2100\t" << (k == 2 ? "1e-05,2e-04" : "-") << "\t" << (k == 2 ? "180" : "4") << "\n";
    for (std::size_t i = 0; i < hs[k].size(); ++i) hist << k + 1 << "\t" << i << "\t" << hs[k][i] << "\n";
  }
  runs.close();
  hist.close();
  Section s;
  s.heading = "Figure 3";
  s.claims = {{"a priori: up to 2×", "up to 1.1×", Verdict::not_reproduced, "scaled"},
              {"a posteriori: up to 3.5×", "up to 1.2×", Verdict::not_reproduced, "scaled"}};
  add_fig3_paper_size(s, r.root.string());
  ASSERT_EQ(s.claims.size(), 2u);
  // Both reach 1e-5: M_BD at 2500, a priori at 1000 (2.5×), a posteriori at 2000 (1.25×).
  EXPECT_NE(s.claims[0].paper_size.find("2.50× at 1e-5 (2500 / 1000)"), std::string::npos) << s.claims[0].paper_size;
  EXPECT_EQ(s.claims[0].verdict, Verdict::reproduced);
  EXPECT_NE(s.claims[1].paper_size.find("1.25× at 1e-5"), std::string::npos) << s.claims[1].paper_size;
  EXPECT_EQ(s.claims[1].verdict, Verdict::partly);
  // The smallest is converged (residual below its value), the second is not.
  EXPECT_NE(s.claims[1].reason.find("90 Ritz values below ε_tol from 180 A-products, the smallest 4.5e-05 0.00014 with "
                                    "residuals 1e-05 0.0002 (1 of the 2 below their value)"),
            std::string::npos)
      << s.claims[1].reason;
  EXPECT_EQ(s.claims[0].measured, "up to 1.1×");  // the scaled measurement stays beside it
  ASSERT_FALSE(s.tables.empty());
  EXPECT_NE(s.tables.back().find("Peak resident memory of the M_BD and a priori runs 2000 MiB against check's "
                                 "estimate of 2100 MiB (within 5 %)."),
            std::string::npos)
      << s.tables.back();
  EXPECT_NE(s.tables.back().find("The a posteriori runs peak at 2000 MiB against 2100 MiB (within 5 %): their "
                                 "estimate bounds dim Z_D by solver.rank where it is given"),
            std::string::npos)
      << s.tables.back();
  const std::string md = render_report({s}, ReportContext{});
  EXPECT_NE(md.find("measured here, paper size"), std::string::npos);
}

// Weak scaling's 2-process problem is the strong study's (the same
// spec_hash): the table says those rows are one measurement, taken by both;
// the 1-process rows (another K) are not.
TEST(PaperSizeFig8, WeakRowsThatAreTheStrongStudysRunsAreSaidToBe) {
  Results r;
  auto write = [&](const std::string& name, const std::vector<std::pair<int, std::string>>& rows) {
    const fs::path dir = r.root / ("scaling_fig8_" + name + "_paper_size");
    fs::create_directories(dir);
    std::ofstream t(dir / "scaling.tsv");
    t << "processes\trun\tscan\tpolariser\tpreconditioner\tcoarse_space\tlabel\tdim_z\tintervals\tlambda_t\t"
         "iterations\tconverged\tfknee_hz\tsamples\tmap_err_i_uk\tmap_err_qu_uk\tsetup_s\tcoarse_setup_s\tsolve_s\t"
         "iter_s\tdepoint_ms\tnoise_ms\tpoint_ms\treduce_ms\tprecond_ms\tspec_hash\n";
    for (const auto& [np, hash] : rows)
      t << np << "\t1\tbig_circles\tmedium\tbd\tnone\tx\t0\t" << (name == "weak" ? 16 * np : 32)
        << "\t8192\t150\tfalse\t0.5,1\t3.2e7\t1\t1\t5\t0\t30\t0.2\t1\t1\t1\t0\t0\t" << hash << "\n";
  };
  write("strong", {{1, "aaaa"}, {2, "bbbb"}});
  write("weak", {{1, "cccc"}, {2, "bbbb"}});
  Section s;
  add_fig8_9_paper_size(s, r.root.string());
  ASSERT_FALSE(s.tables.empty());
  EXPECT_NE(s.tables.back().find("medium polariser), 150 iterations a run, 1 repeat(s) of each"), std::string::npos)
      << s.tables.back();
  EXPECT_NE(s.tables.back().find("The weak rows on 2 processes are the strong study's runs (the same problem, the "
                                 "same spec_hash), measured once"),
            std::string::npos)
      << s.tables.back();
  write("weak", {{1, "cccc"}, {2, "dddd"}});
  Section other;
  add_fig8_9_paper_size(other, r.root.string());
  ASSERT_FALSE(other.tables.empty());
  EXPECT_EQ(other.tables.back().find("strong study's runs"), std::string::npos) << other.tables.back();
}

TEST(PaperSizeFig3, WithoutTheProfileTheScaledVerdictsStayAndTheSectionSaysHowToRunIt) {
  const fs::path empty = fs::temp_directory_path() / ("mapmaker_paper_size_none_" + std::to_string(::getpid()));
  fs::create_directories(empty);
  Section s;
  s.claims = {{"a priori", "up to 1.1×", Verdict::not_reproduced, "scaled"},
              {"a posteriori", "up to 1.2×", Verdict::not_reproduced, "scaled"}};
  add_fig3_paper_size(s, empty.string());
  fs::remove_all(empty);
  EXPECT_TRUE(s.claims[0].paper_size.empty());
  EXPECT_EQ(s.claims[0].reason, "scaled");
  ASSERT_FALSE(s.tables.empty());
  EXPECT_NE(s.tables.back().find("scripts/reproduce.sh --paper-size"), std::string::npos);
}

}  // namespace
}  // namespace mm::report

namespace mm::report {
namespace {

TEST(RunTimes, TheLatestRunOfEachStudyCountsAndTheProfilesAreTotalledApart) {
  const fs::path f = fs::temp_directory_path() / ("mapmaker_times_" + std::to_string(::getpid()) + ".tsv");
  std::ofstream(f) << "2026-12-15T03:56:49+00:00\tfig3\t100\n"
                      "2026-12-15T05:00:00+00:00\tfig3_paper_size\t3000\n"
                      "2026-12-15T06:00:00+00:00\tfig3\t120\n"
                      "2026-12-15T06:10:00+00:00\tfig8_paper_size\t600\n"
                      "2026-12-15T06:11:00+00:00\tfig5_paper\n";  // cut short by a kill
  const std::string md = run_times_markdown(f.string());
  fs::remove(f);
  EXPECT_NE(md.find("scaled profile 2.0 min, paper-size profile 60.0 min"), std::string::npos) << md;
  EXPECT_NE(md.find("| fig3 | scaled | 120 | 2026-12-15T06:00 |"), std::string::npos) << md;
  EXPECT_EQ(run_times_markdown("/nonexistent/times.tsv"), "");
}

TEST(RunTimes, TheRegimeMapIsTotalledOnItsOwnWithTheLoadWhenRecorded) {
  const fs::path f = fs::temp_directory_path() / ("mapmaker_times_regime_" + std::to_string(::getpid()) + ".tsv");
  std::ofstream(f) << "2026-12-15T03:56:49+00:00\tfig3\t100\n"
                      "2026-12-15T09:14:50+00:00\tregime_grid\t1991\t5.84\n"
                      "2026-12-15T09:50:00+00:00\tregime_small_circles\t2109\t6.10\n";
  const std::string regime = run_times_markdown(f.string(), true), others = run_times_markdown(f.string());
  fs::remove(f);
  EXPECT_NE(regime.find("68.3 min in all"), std::string::npos) << regime;
  EXPECT_NE(regime.find("| regime_grid | regime map | 1991 | 2026-12-15T09:14 | 5.84 |"), std::string::npos) << regime;
  EXPECT_EQ(regime.find("fig3"), std::string::npos);
  // The other profiles leave the regime map out, and a file without loads has no load column.
  EXPECT_EQ(others.find("regime_grid"), std::string::npos);
  EXPECT_NE(others.find("| fig3 | scaled | 100 | 2026-12-15T03:56 |\n"), std::string::npos) << others;
}

}  // namespace
}  // namespace mm::report
