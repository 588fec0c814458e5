// The paper-regime report: verdicts that say where they were taken, the a
// posteriori routes apart, timing verdicts from medians with their spread,
// the scan-speed study and the break-even advice.
#include <gtest/gtest.h>

#include <limits>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fake_histories.hpp"
#include "report/markdown.hpp"
#include "report/paper_regime_sections.hpp"
#include "report/paper_size_sections.hpp"
#include "report/runs.hpp"

namespace mm::report {
namespace {
namespace fs = std::filesystem;

struct Results {
  fs::path root = fs::temp_directory_path() / ("mapmaker_paper_regime_test_" + std::to_string(::getpid()));
  Results() { fs::create_directories(root); }
  ~Results() { fs::remove_all(root); }
};

using test::geometric;

// One run of a fake study, with the regime and provenance columns.
struct FakeRun {
  const char* preconditioner;
  const char* coarse_space;
  int dim_z;
  std::vector<double> history;
  double solve_s = 10, coarse_setup_s = 0, speed = 3, rate = 1041.666667, map_err = 1.2;
};

const char* kHeader =
    "run\tscan\tpolariser\tpreconditioner\tcoarse_space\tlabel\tdim_z\teps_tol\tintervals\tlambda_t\titerations\t"
    "converged\tfknee_hz\tsamples\tmap_err_i_uk\tmap_err_qu_uk\tsetup_s\tcoarse_setup_s\tsolve_s\titer_s\t"
    "depoint_ms\tnoise_ms\tpoint_ms\treduce_ms\tprecond_ms\tritz_values\tritz_residuals\tsetup_a_products\t"
    "sample_rate_hz\tscan_speed_deg_s\tlayout\tcommit\n";

void write_study(const fs::path& dir, const std::vector<FakeRun>& runs) {
  fs::create_directories(dir);
  std::ofstream t(dir / "runs.tsv");
  t << kHeader;
  std::ofstream h(dir / "history.tsv");
  h << "run\titer\trel_residual\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const FakeRun& r = runs[k];
    const int its = static_cast<int>(r.history.size()) - 1;
    t << k + 1 << "\tbig_circles\tmedium\t" << r.preconditioner << "\t" << r.coarse_space << "\tx\t" << r.dim_z
      << "\t0.2\t32\t8192\t" << its << "\t" << (r.history.back() <= 1e-6 ? "true" : "false") << "\t0.5,1\t3.2e7\t"
      << r.map_err << "\t2\t14\t" << r.coarse_setup_s << "\t" << r.solve_s << "\t" << r.solve_s / (its + 1)
      << "\t1\t1\t1\t0\t0\t-\t-\t0\t" << r.rate << "\t" << r.speed << "\tconsecutive\tabc1234\n";
    for (std::size_t i = 0; i < r.history.size(); ++i) h << k + 1 << "\t" << i << "\t" << r.history[i] << "\n";
  }
}

// The two a posteriori routes are rows and gains of their own; the better one
// decides the verdict, and every verdict names its speed, case and level.
TEST(PaperRegime, TheAPosterioriRoutesAreApartAndEachVerdictSaysWhereItWasTaken) {
  Results r;
  write_study(r.root / "fig3_paper_size", {{"bd", "none", 0, geometric(240, 40)},
                                           {"two_level", "a_priori", 32, geometric(180, 30)},
                                           {"two_level", "a_posteriori", 60, geometric(120, 20)},
                                           {"two_level", "a_posteriori_cg", 70, geometric(60, 10)}});
  Section s;
  s.heading = "Figure 3";
  s.claims = {{"a priori: up to 2×", "scaled", Verdict::not_reproduced, "scaled"},
              {"a posteriori: up to 3.5×", "scaled", Verdict::not_reproduced, "scaled"}};
  add_fig3_paper_size(s, r.root.string());
  EXPECT_NE(s.claims[0].paper_size.find("medium, K = 32: 1.33× at 1e-6 (240 / 180)"), std::string::npos)
      << s.claims[0].paper_size;
  EXPECT_EQ(s.claims[0].verdict, Verdict::partly);
  EXPECT_EQ(s.claims[0].basis, "paper size, 3.0°/s, medium, K = 32, at 1e-6");
  // All runs reached 1e-6: the reason does not speak of shallower levels.
  EXPECT_EQ(s.claims[0].reason.find("stopped before 1e-6"), std::string::npos) << s.claims[0].reason;
  EXPECT_NE(s.claims[0].reason.find("two_level.md#the-paper-size-profile"), std::string::npos);
  EXPECT_NE(s.claims[1].paper_size.find("medium, K = 32, Arnoldi: 2.00× at 1e-6 (240 / 120)"), std::string::npos)
      << s.claims[1].paper_size;
  EXPECT_NE(s.claims[1].paper_size.find("medium, K = 32, prior PCG: 4.00× at 1e-6 (240 / 60)"), std::string::npos)
      << s.claims[1].paper_size;
  EXPECT_EQ(s.claims[1].verdict, Verdict::reproduced);
  EXPECT_EQ(s.claims[1].basis, "paper size, 3.0°/s, medium, K = 32, prior PCG, at 1e-6");
  ASSERT_FALSE(s.tables.empty());
  EXPECT_NE(s.tables.back().find("3.0°/s (1041.7 Hz), consecutive circles"), std::string::npos) << s.tables.back();
  EXPECT_NE(s.tables.back().find("runs made at commit abc1234"), std::string::npos);
  EXPECT_NE(s.tables.back().find("| medium, K = 32 | a posteriori (prior PCG) | 70 | converged at 60 |"),
            std::string::npos)
      << s.tables.back();
  const std::string md = render_report({s}, ReportContext{});
  EXPECT_NE(md.find("| Figure 3 | 2 | partly reproduced (paper size, 3.0°/s, medium, K = 32, at 1e-6); reproduced "
                    "(paper size, 3.0°/s, medium, K = 32, prior PCG, at 1e-6) |"),
            std::string::npos)
      << md.substr(0, 3000);
}

TEST(PaperRegime, AGainCountedAboveTheTargetLevelIsSaid) {
  Results r;
  // M_BD stops at 1e-5: the gain is counted there, and the reason says so.
  write_study(r.root / "fig3_paper_size",
              {{"bd", "none", 0, geometric(250, 50)}, {"two_level", "a_priori", 32, geometric(300, 45)}});
  Section s;
  s.claims = {{"a priori", "", Verdict::not_run, ""}, {"a posteriori", "", Verdict::not_run, ""}};
  add_fig3_paper_size(s, r.root.string());
  EXPECT_NE(s.claims[0].basis.find("at 1e-5"), std::string::npos) << s.claims[0].basis;
  EXPECT_NE(s.claims[0].reason.find("Where a run stopped before 1e-6"), std::string::npos) << s.claims[0].reason;
}

TEST(SetupVerdict, PartlyNeedsBothSetUpsPaidBack) {
  EXPECT_EQ(setup_verdict(1.7, 1.1), Verdict::reproduced);
  EXPECT_EQ(setup_verdict(1.3, 1.1), Verdict::partly);
  // An a posteriori set-up that is not paid back is no partial reproduction of "~2×".
  EXPECT_EQ(setup_verdict(0.9, 1.4), Verdict::not_reproduced);
  EXPECT_EQ(setup_verdict(1.7, 0.95), Verdict::not_reproduced);
  EXPECT_EQ(setup_verdict(std::nan(""), 1.1), Verdict::not_run);
}

TEST(Spread, MedianAndRangeOverRepeats) {
  std::vector<mm::report::Run> rs(3);
  rs[0].iter_s = 0.3, rs[1].iter_s = 0.1, rs[2].iter_s = 0.2;
  const Spread s = spread_of(rs, &Run::iter_s);
  EXPECT_DOUBLE_EQ(s.median, 0.2);
  EXPECT_DOUBLE_EQ(s.lo, 0.1);
  EXPECT_DOUBLE_EQ(s.hi, 0.3);
  EXPECT_EQ(spread_text(s, 1e3, 0), "200 (100–300 over 3)");
  rs.pop_back();
  EXPECT_DOUBLE_EQ(spread_of(rs, &Run::iter_s).median, 0.2);  // the mean of the middle two
  EXPECT_EQ(spread_text(spread_of({rs[0]}, &Run::iter_s), 1e3, 0), "300");
}

// The break-even medians of "Which preconditioner" took the upper middle
// value of an even count (8 for 1, 1, 8, 17).
TEST(Spread, TheMedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  EXPECT_DOUBLE_EQ(median_of({17, 1, 8, 1}), 4.5);
  EXPECT_DOUBLE_EQ(median_of({3, 1, 2}), 2);
  EXPECT_EQ(median_of({1, std::numeric_limits<double>::infinity()}), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(median_of({})));
}

// Figure 10's reason comes from the breakdown: an excess that sits in work
// the same for every preconditioner, within M_BD's own spread, is noise.
TEST(PaperRegime, Figure10SaysWhereTheExcessTimeSits) {
  Results r;
  const fs::path dir = r.root / "scaling_fig8_strong_paper_size";
  fs::create_directories(dir);
  std::ofstream t(dir / "scaling.tsv");
  t << "processes\trepeat\t" << kHeader;
  const double bd_s[] = {0.100, 0.110, 0.130};
  for (int rep = 1; rep <= 3; ++rep) {
    t << "1\t" << rep << "\t1\tbig_circles\tmedium\tbd\tnone\tx\t0\t0\t32\t8192\t100\tfalse\t0.5,1\t3.2e7\t1\t1\t5\t0\t"
      << 101 * bd_s[rep - 1] << "\t" << bd_s[rep - 1] << "\t30\t40\t30\t0\t1.0\t-\t-\t0\t1041.7\t3\tconsecutive\tabc\n";
    t << "1\t" << rep << "\t2\tbig_circles\tmedium\ttwo_level\ta_priori\tx\t32\t0\t32\t8192\t100\tfalse\t0.5,1\t3.2e7\t1\t"
      << "1\t5\t2\t15.15\t0.150\t50\t60\t37\t0\t3.0\t-\t-\t4\t1041.7\t3\tconsecutive\tabc\n";
  }
  t.close();
  Section s;
  s.claims = {{"the time per iteration is nearly the same", "", Verdict::not_run, ""}};
  add_fig10_paper_size(s, r.root.string());
  EXPECT_NE(s.claims[0].paper_size.find("at most 1.36× M_BD's"), std::string::npos) << s.claims[0].paper_size;
  EXPECT_EQ(s.claims[0].verdict, Verdict::partly);
  EXPECT_EQ(s.claims[0].basis, "paper size, medians of 3");
  EXPECT_NE(s.claims[0].reason.find("40.0 ms an iteration"), std::string::npos) << s.claims[0].reason;
  EXPECT_NE(s.claims[0].reason.find("2.0 ms of it in the preconditioner column"), std::string::npos);
  EXPECT_NE(s.claims[0].reason.find("machine noise"), std::string::npos) << s.claims[0].reason;
  ASSERT_FALSE(s.tables.empty());
  EXPECT_NE(s.tables.back().find("| strong | 1 | M_BD | 110.0 (100.0–130.0 over 3) |"), std::string::npos)
      << s.tables.back();
}

TEST(PaperRegime, TheScanSpeedStudyTabulatesIterationsAndTheMapErrorBySpeed) {
  Results r;
  write_study(r.root / "scan_speed_paper_size",
              {{"bd", "none", 0, geometric(2700, 450), 10, 0, 0.1, 34.72, 20.3},
               {"two_level", "a_priori", 8, geometric(2600, 433.33), 10, 0, 0.1, 34.72, 20.5},
               {"bd", "none", 0, geometric(230, 38.33), 10, 0, 3, 1041.67, 1.5},
               {"two_level", "a_priori", 8, geometric(150, 25), 10, 0, 3, 1041.67, 1.5}});
  const Section s = scan_speed_section(r.root.string());
  ASSERT_TRUE(s.missing.empty()) << s.missing;
  ASSERT_GE(s.tables.size(), 2u);
  EXPECT_NE(s.tables[0].find("| 0.10 | 34.7 | 0.87 | 2700 | 2600 (1.04×) | 20.30 |"), std::string::npos) << s.tables[0];
  EXPECT_NE(s.tables[0].find("| 3.00 | 1041.7 | 26.20 | 230 | 150 (1.53×) | 1.50 |"), std::string::npos) << s.tables[0];
  EXPECT_NE(s.tables[1].find("M_BD needs 230 iterations at 3.0°/s and 2700 at 0.10°/s"), std::string::npos)
      << s.tables[1];
}

TEST(PaperRegime, TheAdviceGivesOneSolveGainsAndBreakEvenCounts) {
  Results r;
  write_study(r.root / "fig3_paper_size", {{"bd", "none", 0, geometric(240, 40), 20},
                                           {"two_level", "a_priori", 32, geometric(120, 20), 10, 5},
                                           {"two_level", "a_posteriori", 60, geometric(250, 40), 25, 30}});
  const Section s = which_preconditioner_section(r.root.string());
  EXPECT_FALSE(s.in_summary);
  ASSERT_GE(s.tables.size(), 2u);
  // a priori: 20 / (10 + 5) = 1.33×, pays after ceil(5 / 10) = 1 solve; Arnoldi saves no time.
  EXPECT_NE(s.tables[0].find("| medium, K = 32 | a priori | 240 / 120 | 20.0 / 10.0 | 5.0 | 1.33× | 1 |"),
            std::string::npos)
      << s.tables[0];
  EXPECT_NE(s.tables[0].find("| a posteriori (Arnoldi) | 240 / 250 | 20.0 / 25.0 | 30.0 | 0.36× | never"),
            std::string::npos)
      << s.tables[0];
  EXPECT_NE(s.tables[1].find("**a priori**: one solve with its set-up 1.33× M_BD's speed"), std::string::npos)
      << s.tables[1];
}

}  // namespace
}  // namespace mm::report
