#include "experiments/io/tsv_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace mm::exp {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TsvTable, WritesAHeaderAndOneLinePerRow) {
  TsvTable t({"a", "b"});
  t.add({"1", "x"});
  t.add({"2", "y"});
  EXPECT_EQ(t.str(), "a\tb\n1\tx\n2\ty\n");
  EXPECT_THROW(t.add({"3"}), std::logic_error);
}

TEST(TsvTable, KeepsEveryRowOnOneLineWhateverItsCellsHold) {
  TsvTable t({"a", "label"});
  t.add({"1", "fknee\t0.5\nsecond line\r"});
  EXPECT_EQ(t.str(), "a\tlabel\n1\tfknee 0.5 second line \n");
}

TEST(TsvTable, ReplacesTheFileAtomicallyAndLeavesNoTemporary) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tsv_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "t.tsv").string();
  write_file_atomically(path, "old\n");
  TsvTable t({"c"});
  t.add({"new"});
  t.write(path);
  EXPECT_EQ(slurp(path), "c\nnew\n");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  // An unwritable target leaves the old contents alone and says so.
  EXPECT_THROW(write_file_atomically((dir / "missing" / "t.tsv").string(), "x"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(TsvTable, NumbersRoundTrip) {
  const double v = 0.1234567890123;
  EXPECT_NEAR(std::stod(fmt_double(v)), v, 1e-10 * v);
  EXPECT_EQ(fmt_seconds(1.23456), "1.2346");
}

}  // namespace
}  // namespace mm::exp
