#include "experiments/run/run_journal.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace mm::exp {
namespace {

namespace fs = std::filesystem;

class RunJournal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("mapmaker_journal_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    rec_.spec_hash = "0123456789abcdef";
    rec_.spec_text = "seed=1\nsolver.tolerance=1e-06\n";
    rec_.solves.push_back({{"", "1", "grid"}, {"1", "0.5", "0.01"}, {{"smallest", "1", "0.25"}}, "12.5"});
    rec_.solves.push_back({{"", "1", "grid"}, {"1", "0.1"}, {}, ""});
    rec_.solves[0].coarse_drift = {"1e-18", "2.5e-12", "9.9e-09"};  // a two-level solve's ‖Qᵀr‖/‖r‖
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
  RunRecord rec_;
};

TEST_F(RunJournal, AnEntryReadsBackAsItWasWritten) {
  write_journal_entry(dir_, rec_);
  std::string why;
  const auto got = read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 3, 3, why);
  ASSERT_TRUE(got) << why;
  ASSERT_EQ(got->solves.size(), 2u);
  EXPECT_EQ(got->solves[0].row, rec_.solves[0].row);
  EXPECT_EQ(got->solves[0].history, rec_.solves[0].history);
  EXPECT_EQ(got->solves[0].spectrum, rec_.solves[0].spectrum);
  EXPECT_EQ(got->solves[0].kappa, "12.5");
  EXPECT_EQ(got->solves[0].coarse_drift, rec_.solves[0].coarse_drift);
  EXPECT_EQ(got->solves[1].history, rec_.solves[1].history);
  EXPECT_TRUE(got->solves[1].coarse_drift.empty());
  EXPECT_TRUE(got->solves[1].kappa.empty());
}

// An entry written before runs.tsv's last columns were appended is read with
// them "-", so a --resume keeps the runs it holds.
TEST_F(RunJournal, AnEntryOfTheOlderWidthIsReadWithTheNewColumnsEmpty) {
  write_journal_entry(dir_, rec_);
  std::string why;
  const auto got = read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 5, 3, why);
  ASSERT_TRUE(got) << why;
  const std::vector<std::string> padded{"", "1", "grid", "-", "-"};
  EXPECT_EQ(got->solves[0].row, padded);
  EXPECT_EQ(got->solves[0].history, rec_.solves[0].history);
}

// An entry edited by hand (an iterations cell, a history line) was taken as
// is (issue 31): its end line's digest no longer matches. Entries of version
// 1, written before the digest, are still read.
TEST_F(RunJournal, AnEditedEntryIsNotUsedAndAnOlderOneWithoutDigestIs) {
  write_journal_entry(dir_, rec_);
  const std::string path = journal_entry_path(dir_, rec_.spec_hash);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::string why;
  std::string edited = text;
  edited.replace(edited.find("history\t0\t0.5"), 13, "history\t0\t0.4");
  std::ofstream(path) << edited;
  EXPECT_FALSE(read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 3, 3, why));
  EXPECT_NE(why.find("digest does not match its text"), std::string::npos) << why;
  std::string dropped = text;
  dropped.erase(dropped.find("history\t1\t0.1\n"), 14);
  std::ofstream(path) << dropped;
  EXPECT_FALSE(read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 3, 3, why));
  EXPECT_NE(why.find("digest does not match its text"), std::string::npos) << why;
  // Version 1: no digest on the end line.
  std::string v1 = text;
  v1.replace(0, 18, "mapmaker-journal\t1");
  v1.erase(v1.rfind('\t'), v1.size() - v1.rfind('\t') - 1);
  std::ofstream(path) << v1;
  const auto old = read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 3, 3, why);
  ASSERT_TRUE(old) << why << "\n" << v1;
  EXPECT_EQ(old->solves[0].history, rec_.solves[0].history);
}

TEST_F(RunJournal, AMissingTruncatedOrForeignEntryIsNotUsed) {
  std::string why;
  EXPECT_FALSE(read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 3, 3, why));
  EXPECT_EQ(why, "no entry");
  write_journal_entry(dir_, rec_);
  // Another spec that happens to have the same hash.
  EXPECT_FALSE(read_journal_entry(dir_, rec_.spec_hash, "seed=2\n", 3, 3, why));
  EXPECT_NE(why.find("another spec"), std::string::npos) << why;
  // A table of another width than the two it may have (runs.tsv grew columns since).
  EXPECT_FALSE(read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 5, 4, why));
  EXPECT_NE(why.find("expected 7"), std::string::npos) << why;
  // Cut before its end line.
  const std::string path = journal_entry_path(dir_, rec_.spec_hash);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(path) << text.substr(0, text.rfind("end\t"));
  EXPECT_FALSE(read_journal_entry(dir_, rec_.spec_hash, rec_.spec_text, 3, 3, why));
  EXPECT_NE(why.find("incomplete"), std::string::npos) << why;
}

}  // namespace
}  // namespace mm::exp
