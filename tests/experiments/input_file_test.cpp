// Inputs that are not regular files are named before anything reads them: a
// FIFO as the experiment file or as tod.npy hung the CLI (issue 31).
#include "experiments/io/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "experiments/io/npy_file.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"
#include "run_mapmaker.hpp"

namespace mm::exp {
namespace {
namespace fs = std::filesystem;

class InputFile : public mm::test::ScratchDirTest {
 protected:
  InputFile() : ScratchDirTest("input_file") {}
};

TEST_F(InputFile, ARegularReadableFileWithinTheLimitPasses) {
  const std::string f = (dir_ / "a.yaml").string();
  std::ofstream(f) << "name: x\n";
  EXPECT_EQ(input_file_problem(f), "");
  EXPECT_EQ(input_file_problem(f, 8), "");
  EXPECT_EQ(input_file_problem(f, 4), "is 0.0 MB, more than the 0.0 MB such a file may have");
  // A symlink to it is its target.
  fs::create_symlink(f, dir_ / "link.yaml");
  EXPECT_EQ(input_file_problem((dir_ / "link.yaml").string()), "");
}

TEST_F(InputFile, FifosDirectoriesAndMissingFilesAreNamed) {
  const std::string fifo = (dir_ / "tod.npy").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(input_file_problem(fifo), "is a FIFO, not a regular file");
  EXPECT_EQ(input_file_problem(dir_.string()), "is a directory, not a regular file");
  EXPECT_EQ(input_file_problem((dir_ / "none").string()), "no such file");
  // The readers say so instead of blocking on the FIFO.
  try {
    read_npy_header(fifo);
    FAIL() << "a FIFO was read as .npy";
  } catch (const NpyError& e) {
    EXPECT_NE(std::string(e.what()).find("tod.npy: is a FIFO, not a regular file"), std::string::npos) << e.what();
  }
  const std::string exp = (dir_ / "e.yaml").string();
  ASSERT_EQ(::mkfifo(exp.c_str(), 0600), 0);
  try {
    load_experiment(exp, {}, ".");
    FAIL() << "a FIFO was read as an experiment";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("e.yaml: is a FIFO, not a regular file"), std::string::npos) << e.what();
  }
}

TEST_F(InputFile, AnUnreadableFileSaysWhy) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file";
  const std::string f = (dir_ / "secret.yaml").string();
  std::ofstream(f) << "name: x\n";
  fs::permissions(f, fs::perms::none);
  EXPECT_EQ(input_file_problem(f), "cannot be read: Permission denied");
}

TEST_F(InputFile, AnExperimentFileOfManyMegabytesIsRefusedBeforeItIsParsed) {
  const std::string f = (dir_ / "big.yaml").string();
  {
    std::ofstream out(f);
    out << "name: x\nunknown: [";
    const std::string chunk(1000, '1');
    for (int i = 0; i < 17000; ++i) out << chunk << ", ";
    out << "1]\n";
  }
  try {
    load_experiment(f, {}, ".");
    FAIL() << "a 17 MB experiment file was parsed";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("is 17.0 MB, more than the 16.0 MB such a file may have"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mm::exp
