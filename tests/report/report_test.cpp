#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "report/markdown.hpp"
#include "report/study_sections.hpp"
#include "report/tsv_reader.hpp"

namespace mm::report {
namespace {
namespace fs = std::filesystem;

// A results folder of its own per test, removed afterwards.
struct Results {
  fs::path root = fs::temp_directory_path() / ("mapmaker_report_test_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Results() { fs::create_directories(root); }
  ~Results() { fs::remove_all(root); }
  void write(const std::string& rel, const std::string& text) const {
    fs::create_directories((root / rel).parent_path());
    std::ofstream(root / rel) << text;
  }
};

// runs.tsv with the columns the report reads; one line per
// (run, scan, preconditioner, coarse_space, dim_z, fknee, iterations).
std::string runs_tsv(const std::vector<std::tuple<int, std::string, std::string, std::string, int, double, int>>& rows) {
  std::string s =
      "run\tscan\tpolariser\tpreconditioner\tcoarse_space\tlabel\tdim_z\tintervals\tlambda_t\titerations\tconverged\t"
      "fknee_hz\tsamples\tmap_err_i_uk\tmap_err_qu_uk\tsetup_s\tcoarse_setup_s\tsolve_s\titer_s\tdepoint_ms\t"
      "noise_ms\tpoint_ms\treduce_ms\tprecond_ms\n";
  for (const auto& [run, scan, pre, cs, dim, fk, it] : rows)
    s += std::to_string(run) + "\t" + scan + "\tfast\t" + pre + "\t" + cs + "\tx\t" + std::to_string(dim) +
         "\t1\t8192\t" + std::to_string(it) + "\ttrue\t" + std::to_string(fk) + "\t1e6\t1\t1\t0\t0\t1\t0.01\t1\t1\t1\t0\t0\n";
  return s;
}

TEST(FactorVerdict, ReproducedAt80PercentPartlyAbove1Point2) {
  EXPECT_EQ(factor_verdict(4.0, 5.0), Verdict::reproduced);
  EXPECT_EQ(factor_verdict(3.9, 5.0), Verdict::partly);
  EXPECT_EQ(factor_verdict(1.2, 5.0), Verdict::partly);
  EXPECT_EQ(factor_verdict(1.19, 5.0), Verdict::not_reproduced);
  EXPECT_EQ(factor_verdict(kNaN, 5.0), Verdict::not_run);
}

TEST(Table, NamesTheFileAndTheMissingColumnOrRaggedLine) {
  Results r;
  r.write("t.tsv", "a\tb\n1\t2\n3\n");
  try {
    Table::read((r.root / "t.tsv").string());
    FAIL() << "a ragged table was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3 has 1 cells for 2 columns"), std::string::npos) << e.what();
  }
  r.write("u.tsv", "a\tb\n1\tx\n");
  const Table t = Table::read((r.root / "u.tsv").string());
  EXPECT_DOUBLE_EQ(t.number(0, "a"), 1.0);
  EXPECT_THROW(t.number(0, "b"), std::runtime_error);
  EXPECT_THROW(t.text(0, "c"), std::runtime_error);
}

TEST(Fig4Section, JudgesTheGainWhereThePaperClaimsItAndWhetherTheBdPlateauGrows) {
  Results r;
  r.write("fig4/runs.tsv", runs_tsv({{1, "grid", "bd", "none", 0, 0.5, 100},
                                     {2, "grid", "two_level", "a_posteriori", 10, 0.5, 50},
                                     {3, "grid", "bd", "none", 0, 2.0, 300},
                                     {4, "grid", "two_level", "a_posteriori", 20, 2.0, 60},
                                     {5, "small_circles", "bd", "none", 0, 0.5, 200},
                                     {6, "small_circles", "two_level", "a_posteriori", 5, 0.5, 190},
                                     {7, "small_circles", "bd", "none", 0, 2.0, 150},
                                     {8, "small_circles", "two_level", "a_posteriori", 9, 2.0, 100}}));
  std::string history = "run\titer\trel_residual\n";
  for (int run = 1; run <= 8; ++run) history += std::to_string(run) + "\t0\t1\n" + std::to_string(run) + "\t9\t1e-6\n";
  r.write("fig4/history.tsv", history);
  const Section s = fig4_section(r.root.string());
  ASSERT_TRUE(s.missing.empty()) << s.missing;
  ASSERT_EQ(s.claims.size(), 2u);
  // Case 2's M_BD count falls from 200 to 150 as f_knee rises: the plateau claim fails.
  EXPECT_EQ(s.claims[0].verdict, Verdict::not_reproduced);
  // The claim is case 2's at its highest knee: 150 / 100 = 1.5×, partly, though
  // case 1 reaches 300 / 60 = 5×, which is said beside it.
  EXPECT_NE(s.claims[1].measured.find("1.50× (case 2, f_knee = 2.00)"), std::string::npos) << s.claims[1].measured;
  EXPECT_NE(s.claims[1].measured.find("the largest anywhere 5.00× (case 1, f_knee = 2.00)"), std::string::npos)
      << s.claims[1].measured;
  EXPECT_EQ(s.claims[1].verdict, Verdict::partly);
}

TEST(Report, AStudyNotRunIsSaidSoAndCounted) {
  Results r;
  const Section s = fig3_section(r.root.string());
  EXPECT_NE(s.missing.find("fig3/runs.tsv"), std::string::npos) << s.missing;
  const std::string md = render_report({s}, {"scripts/reproduce.sh", "abc", "2 cores", "figures"});
  EXPECT_NE(md.find("## Figure 3"), std::string::npos);
  EXPECT_NE(md.find("**Not run here:**"), std::string::npos);
  EXPECT_NE(md.find("1 studies not run"), std::string::npos);
}

}  // namespace
}  // namespace mm::report
