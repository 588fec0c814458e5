// `run --resume` and `run --reuse` through the binary: a resumed sweep, with
// a failed run, matches an uninterrupted one, and --reuse takes only
// identical, successful runs from another folder's journal.
#include <gtest/gtest.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_mapmaker.hpp"
#include "tiny_experiment.hpp"

namespace {

namespace fs = std::filesystem;

using mm::test::column;
using mm::test::mapmaker;
using mm::test::read_tsv;
using mm::test::slurp;

class Resume : public mm::test::TinyExperimentTest {
 protected:
  Resume() : TinyExperimentTest("resume") {}
};

// A sweep with a failed run, resumed, gives the tables of an uninterrupted one.
// The failure: the second run's FFTW wisdom file is not wisdom, so it fails
// (and is journalled as failed) after the first run's journal entry is
// written; the file is then emptied (same path, so the same spec) and the
// sweep resumed, first as is (the recorded failure stays), then with
// --retry-failed. (A C_ell table cut short served here until `check` read
// the table: a file only the run reads is what fails a run, not the parse.)
TEST_F(Resume, AResumedSweepSkipsFinishedRunsAndMatchesAnUninterruptedOne) {
  std::ofstream(dir_ / "two.yaml") << "name: two\nseed: 5\n"
                                      "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                      "sky: {nside: 32}\nsolver: {lambda_t: 128}\n"
                                      "output: {maps: true}\n"
                                      "sweep:\n  solver.fft_wisdom: [a.w, b.w]\n";
  const auto full = mapmaker({"run", "two.yaml", "--out", "full"}, dir_);
  ASSERT_EQ(full.status, 0) << full.output;

  std::ofstream(dir_ / "b.w") << "not wisdom\n";
  const auto broken = mapmaker({"run", "two.yaml", "--out", "res"}, dir_);
  ASSERT_EQ(broken.status, 4) << broken.output;
  EXPECT_EQ(read_tsv(dir_ / "res" / "runs.tsv").size(), 3u);
  std::ofstream(dir_ / "b.w", std::ios::trunc).flush();  // an empty file: no wisdom yet

  const auto kept = mapmaker({"run", "two.yaml", "--out", "res", "--resume"}, dir_);
  EXPECT_EQ(kept.status, 4) << kept.output;
  EXPECT_NE(kept.output.find("its recorded failure is taken from journal/"), std::string::npos) << kept.output;

  const auto resumed = mapmaker({"run", "two.yaml", "--out", "res", "--resume", "--retry-failed"}, dir_);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("run 1/2: solver.fft_wisdom=a.w: resumed from journal/"), std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("resume: 1 of 2 runs taken from the journal, 1 solved"), std::string::npos)
      << resumed.output;

  const auto want = read_tsv(dir_ / "full" / "runs.tsv"), got = read_tsv(dir_ / "res" / "runs.tsv");
  ASSERT_EQ(got.size(), 3u);
  ASSERT_EQ(got[0], want[0]);
  EXPECT_EQ(got[0].back(), "spec_hash");
  ASSERT_EQ(got[0].size(), 63u);  // 62 columns, then spec_hash
  // The regime and the build that made the run, taken back from the journal on a resume.
  EXPECT_EQ(got[0][58], "sample_rate_hz");
  EXPECT_EQ(got[0][61], "commit");
  for (std::size_t r = 1; r < got.size(); ++r) {
    EXPECT_NE(got[r][61], "-");
    EXPECT_FALSE(got[r][61].empty());
  }
  // Measurements of the machine, not of the run: timings and the peak memory.
  const std::set<std::string> timing{"sim_s", "setup_s", "coarse_setup_s", "setup_amortised_s", "solve_s", "iter_s",
                                     "depoint_ms", "noise_ms", "point_ms", "reduce_ms", "precond_ms", "prior_s",
                                     "ritz_s", "az_s", "factor_s", "correction_s", "peak_rss_mib",
                                     "peak_phases_mib", "peak_private_mib"};
  for (std::size_t r = 1; r < got.size(); ++r)
    for (std::size_t c = 0; c < got[0].size(); ++c)
      if (!timing.count(got[0][c])) {
        EXPECT_EQ(got[r][c], want[r][c]) << "row " << r << " column " << got[0][c];
      }
  EXPECT_NE(got[1].back(), got[2].back());
  EXPECT_EQ(slurp(dir_ / "res" / "history.tsv"), slurp(dir_ / "full" / "history.tsv"));
  // The solved maps of both runs, resumed or not, are the uninterrupted ones.
  for (const char* f : {"run1_map.fits", "run2_map.fits"}) {
    Healpix_Map<double> a, b;
    read_Healpix_map_from_fits((dir_ / "full" / f).string(), a, 1);
    read_Healpix_map_from_fits((dir_ / "res" / f).string(), b, 1);
    ASSERT_EQ(a.Npix(), b.Npix()) << f;
    for (int p = 0; p < a.Npix(); ++p) ASSERT_EQ(a[p], b[p]) << f << " pixel " << p;
  }
  // Resuming a complete result solves nothing; without --resume all is solved again.
  const auto again = mapmaker({"run", "two.yaml", "--out", "res", "--resume"}, dir_);
  EXPECT_NE(again.output.find("resume: 2 of 2 runs taken from the journal, 0 solved"), std::string::npos)
      << again.output;
  const auto fresh = mapmaker({"run", "two.yaml", "--out", "res"}, dir_);
  EXPECT_EQ(fresh.output.find("resumed from journal"), std::string::npos) << fresh.output;
}

// --reuse takes the runs another folder's journal holds with the very same
// spec, and only successes: here the other folder's second run failed (its
// FFTW wisdom file not wisdom, then emptied), so it is solved; the result matches an
// uninterrupted run, and the adopted entry is this folder's own from then on.
TEST_F(Resume, ReuseTakesIdenticalSuccessfulRunsFromAnotherFoldersJournal) {
  std::ofstream(dir_ / "two.yaml") << "name: two\nseed: 5\n"
                                      "scan: {nside: 32, grid: {lines: 24, passes: 2}}\n"
                                      "sky: {nside: 32}\nsolver: {lambda_t: 128}\n"
                                      "output: {maps: true, plots: false}\n"
                                      "sweep:\n  solver.fft_wisdom: [a.w, b.w]\n";
  std::ofstream(dir_ / "b.w") << "not wisdom\n";
  ASSERT_EQ(mapmaker({"run", "two.yaml", "--out", "other"}, dir_).status, 4);
  std::ofstream(dir_ / "b.w", std::ios::trunc).flush();  // an empty file: no wisdom yet
  const auto full = mapmaker({"run", "two.yaml", "--out", "full"}, dir_);
  ASSERT_EQ(full.status, 0) << full.output;

  const auto r = mapmaker({"run", "two.yaml", "--out", "res", "--reuse", "other"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("run 1: the same run is in other: its journal entry is taken (--reuse)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("resume: 1 of 2 runs taken from the journal, 1 solved"), std::string::npos) << r.output;
  const auto want = read_tsv(dir_ / "full" / "runs.tsv"), got = read_tsv(dir_ / "res" / "runs.tsv");
  ASSERT_EQ(got.size(), 3u);
  for (const char* col : {"iterations", "rel_residual", "map_err_i_uk", "spec_hash", "reason"}) {
    const auto c = static_cast<std::size_t>(std::find(got[0].begin(), got[0].end(), col) - got[0].begin());
    ASSERT_LT(c, got[0].size()) << col;
    for (std::size_t row = 1; row < 3; ++row) EXPECT_EQ(got[row][c], want[row][c]) << col << " row " << row;
  }
  EXPECT_EQ(slurp(dir_ / "res" / "history.tsv"), slurp(dir_ / "full" / "history.tsv"));
  Healpix_Map<double> a, b;
  read_Healpix_map_from_fits((dir_ / "full" / "run1_map.fits").string(), a, 1);
  read_Healpix_map_from_fits((dir_ / "res" / "run1_map.fits").string(), b, 1);
  ASSERT_EQ(a.Npix(), b.Npix());
  for (int p = 0; p < a.Npix(); ++p) ASSERT_EQ(a[p], b[p]) << "pixel " << p;
  // Both entries are this folder's now.
  const auto again = mapmaker({"run", "two.yaml", "--out", "res", "--resume"}, dir_);
  EXPECT_NE(again.output.find("resume: 2 of 2 runs taken from the journal, 0 solved"), std::string::npos)
      << again.output;

  const auto bad = mapmaker({"run", "two.yaml", "--out", "x", "--reuse", "nowhere"}, dir_);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--reuse nowhere: not a result folder of mapmaker run (it has no journal/)"),
            std::string::npos)
      << bad.output;
}

// The thread count is where a run ran, not what it solved: a --resume with
// other threads takes the entries and says so (issue 31: every run was
// solved again when OMP_NUM_THREADS changed).
TEST_F(Resume, AResumeWithOtherThreadsTakesTheEntriesAndSaysSo) {
  const auto first = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "output.plots=false", "--set",
                               "solver.threads=1"},
                              dir_);
  ASSERT_EQ(first.status, 0) << first.output;
  const auto again = mapmaker({"run", "tiny.yaml", "--out", "out", "--resume", "--set", "output.plots=false",
                               "--set", "solver.threads=2"},
                              dir_);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("resume: 2 of 2 runs taken from the journal, 0 solved"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("its entry was solved with 1 thread, this process has 2: taken as is"),
            std::string::npos)
      << again.output;
  const auto rows = read_tsv(dir_ / "out" / "runs.tsv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][column(rows[0], "threads")], "1");  // the row says what solved it
}

}  // namespace
