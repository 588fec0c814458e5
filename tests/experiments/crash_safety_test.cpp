// Crash safety (docs/experiments.md, "Crash safety"): one writer per folder,
// journal maps verified on --resume, an export replaced as a whole (the
// fault-injection tests fail each step: fault_injection_test.cpp).
#include <gtest/gtest.h>
#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "experiments/io/folder_lock.hpp"
#include "experiments/run/memory_guard.hpp"
#include "run_mapmaker.hpp"

namespace {

namespace fs = std::filesystem;
using mm::exp::FolderLock;
using mm::exp::ResourceError;
using mm::test::mapmaker;
using mm::test::read_tsv;

class CrashSafety : public mm::test::ScratchDirTest {
 protected:
  CrashSafety() : ScratchDirTest("crash") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(dir_ / "tiny.yaml") << "name: tiny\nseed: 5\n"
                                         "scan: {nside: 32, polariser: fast, grid: {lines: 24, passes: 2}}\n"
                                         "sky: {nside: 32, cl_file: " MAPMAKER_SOURCE_ROOT "/data/FFP10_wdipole_lensedCls.dat}\n"
                                         "solver: {lambda_t: 128}\noutput: {maps: true, plots: false}\n"
                                         "sweep:\n  noise.fknee_hz: [0.5, 1.0]\n";
  }
};

TEST_F(CrashSafety, AFolderLockRefusesASecondHolderNamingTheFirstAndIsFreedWithIt) {
  const std::string dir = (dir_ / "locked").string();
  std::optional<FolderLock> first(FolderLock::acquire(dir, "run"));
  try {
    FolderLock::acquire(dir, "export");
    FAIL() << "a second lock was granted";
  } catch (const ResourceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir + " is in use by process " + std::to_string(::getpid()) + " (mapmaker run since "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("one writer per folder"), std::string::npos) << what;
  }
  first.reset();
  EXPECT_NO_THROW(FolderLock::acquire(dir, "export"));
}

// The lock is written into: never through a symbolic link to a user's file,
// nor into a FIFO (issue 31).
TEST_F(CrashSafety, AFolderLockThatIsASymbolicLinkOrNotAPlainFileIsRefusedAndTheFileBehindItKept) {
  const fs::path user = dir_ / "my_notes.txt";
  std::ofstream(user) << "keep me\n";
  auto refused = [&](const std::string& dir, const std::string& says) {
    try {
      FolderLock::acquire(dir, "run");
      ADD_FAILURE() << dir << ": the lock was granted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(dir + "/.lock"), std::string::npos) << e.what();
    }
    std::ifstream in(user);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "keep me\n") << dir;
  };
  fs::create_directories(dir_ / "sym");
  fs::create_symlink(user, dir_ / "sym" / ".lock");
  refused((dir_ / "sym").string(), "is a symbolic link");
  fs::create_directories(dir_ / "fifo");
  ASSERT_EQ(::mkfifo((dir_ / "fifo" / ".lock").c_str(), 0644), 0);
  refused((dir_ / "fifo").string(), "is not a plain file");
}

TEST_F(CrashSafety, ASecondRunIntoTheSameFolderIsRefusedAtOnceAndLeavesItAlone) {
  ASSERT_EQ(mapmaker({"run", "tiny.yaml", "--out", "out"}, dir_).status, 0);
  const auto before = read_tsv(dir_ / "out" / "runs.tsv");
  const FolderLock held = FolderLock::acquire((dir_ / "out").string(), "run");  // the first writer, still running
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "out", "--set", "noise.sigma2_k2=1e-9"}, dir_);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("mapmaker: error: out is in use by process " + std::to_string(::getpid())), std::string::npos)
      << r.output;
  EXPECT_EQ(read_tsv(dir_ / "out" / "runs.tsv"), before);
  const auto e = mapmaker({"export", "tiny.yaml", "--out", "out"}, dir_);
  EXPECT_EQ(e.status, 1) << e.output;
  EXPECT_NE(e.output.find("is in use by process"), std::string::npos) << e.output;
}

TEST_F(CrashSafety, AJournalMapCutShortIsSolvedAgainOnResumeAndTheResultMatchesAnUninterruptedRun) {
  ASSERT_EQ(mapmaker({"run", "tiny.yaml", "--out", "full"}, dir_).status, 0);
  ASSERT_EQ(mapmaker({"run", "tiny.yaml", "--out", "res"}, dir_).status, 0);
  // A kill while a map was rewritten in place: the entry stays, its map is cut short.
  fs::path victim;
  for (const auto& f : fs::directory_iterator(dir_ / "res" / "journal"))
    if (f.path().extension() == ".fits") victim = f.path();
  ASSERT_FALSE(victim.empty());
  fs::resize_file(victim, fs::file_size(victim) / 2);
  const auto r = mapmaker({"run", "tiny.yaml", "--out", "res", "--resume"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("does not match the entry's digest (cut short or rewritten)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("resume: 1 of 2 runs taken from the journal, 1 solved"), std::string::npos) << r.output;
  // The maps' values (their FITS headers carry the write date).
  for (const char* map : {"run1_map.fits", "run2_map.fits"})
    for (int column : {1, 2, 3}) {
      Healpix_Map<double> a, b;
      read_Healpix_map_from_fits((dir_ / "full" / map).string(), a, column);
      read_Healpix_map_from_fits((dir_ / "res" / map).string(), b, column);
      ASSERT_EQ(a.Npix(), b.Npix());
      for (int p = 0; p < a.Npix(); ++p) ASSERT_EQ(a[p], b[p]) << map << " column " << column << " pixel " << p;
    }
}

TEST_F(CrashSafety, AReExportReplacesTheWholeFolderSoNothingReadsAMixedProblem) {
  const std::vector<std::string> one{"--set", "sweep.noise.fknee_hz=[1.0]"};
  std::vector<std::string> exp{"export", "tiny.yaml", "--out", "exp"};
  exp.insert(exp.end(), one.begin(), one.end());
  ASSERT_EQ(mapmaker(exp, dir_).status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "exp" / "manifest.yaml"));
  // A damaged export (a folder in place of the TOD) and a note of the user's:
  // the re-export is staged beside it and swapped in whole, the note carried over.
  fs::remove(dir_ / "exp" / "tod.npy");
  fs::create_directory(dir_ / "exp" / "tod.npy");
  std::ofstream(dir_ / "exp" / "tod.npy" / "keep") << "x";
  std::ofstream(dir_ / "exp" / "notes.txt") << "mine";
  std::vector<std::string> again = exp;
  again.insert(again.end(), {"--set", "seed=6"});
  const auto r = mapmaker(again, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "exp" / "tod.npy"));
  EXPECT_EQ(mm::test::slurp(dir_ / "exp" / "notes.txt"), "mine");
  EXPECT_NE(mm::test::slurp(dir_ / "exp" / "manifest.yaml").find("seed: 6"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".exp.staging."), std::string::npos) << e.path();
  std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: exp}\n";
  const auto c = mapmaker({"check", "imp.yaml"}, dir_);
  EXPECT_EQ(c.status, 0) << c.output;
}

TEST_F(CrashSafety, AResultInTheCurrentFolderIsReplacedEntryByEntryWithAWarningKeepingOtherFiles) {
  // The current folder cannot be swapped with one rename (the process, and
  // the shell, would be left in the old contents): its entries are replaced.
  ASSERT_EQ(mapmaker({"run", "tiny.yaml", "--out", "."}, dir_).status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "run2_map.fits"));
  const auto r = mapmaker({"run", "tiny.yaml", "--out", ".", "--set", "sweep.noise.fknee_hz=[2.0]"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("cannot be replaced as a whole with one rename: its entries are replaced one at a time"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "run2_map.fits"));  // the old result's, gone with it
  EXPECT_TRUE(fs::exists(dir_ / "tiny.yaml"));
  EXPECT_EQ(read_tsv(dir_ / "runs.tsv").size(), 2u);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".staging."), std::string::npos) << e.path();
}

}  // namespace
