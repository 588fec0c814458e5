#include "solver/band_toeplitz.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "tiny_problem.hpp"

namespace mm {
namespace {

// y_i = Σ_{|k| ≤ λ} c_|k| x_{i+k}, zero outside [0, n): the Toeplitz product by definition.
std::vector<double> direct_product(const std::vector<double>& row, const std::vector<double>& x) {
  const auto n = static_cast<long>(x.size());
  const auto lam = static_cast<long>(row.size()) - 1;
  std::vector<double> y(x.size(), 0.0);
  for (long i = 0; i < n; ++i)
    for (long k = -lam; k <= lam; ++k)
      if (i + k >= 0 && i + k < n) y[static_cast<std::size_t>(i)] += row[static_cast<std::size_t>(std::labs(k))] * x[static_cast<std::size_t>(i + k)];
  return y;
}

std::vector<double> decaying_row(std::size_t lam) {
  std::vector<double> row(lam + 1);
  for (std::size_t k = 0; k <= lam; ++k) row[k] = std::exp(-0.05 * static_cast<double>(k)) * std::cos(0.3 * static_cast<double>(k));
  return row;
}

struct Case {
  std::size_t n, lambda, block;  // block 0 = automatic
};

class BandToeplitzProduct : public ::testing::TestWithParam<Case> {};

TEST_P(BandToeplitzProduct, MatchesTheDirectSum) {
  const auto [n, lam, block] = GetParam();
  FftPlanCache plans;
  const auto row = decaying_row(lam);
  const BandToeplitz t(row, n, plans, block);
  FftBuffer buf(t.block_length());
  const auto x = test::random_vector(n, 7);
  std::vector<double> y(n);
  t.apply(x, y, buf);
  std::vector<double> used(row.begin(), row.begin() + static_cast<long>(std::min(row.size(), n)));
  const auto want = direct_product(used, x);
  double scale = 0;
  for (double v : want) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(y[i], want[i], 1e-12 * scale) << "sample " << i;
}

INSTANTIATE_TEST_SUITE_P(
    LengthsBandsAndBlocks, BandToeplitzProduct,
    ::testing::Values(Case{1, 0, 0}, Case{17, 0, 0},       // diagonal
                      Case{50, 8, 0},                      // one block
                      Case{1000, 8, 32},                   // many blocks, B = 16
                      Case{1000, 15, 64},                  // B = 34, ragged last block
                      Case{333, 40, 128},                  // interval shorter than two blocks
                      Case{100, 20, 256},                  // interval shorter than one block
                      Case{5000, 100, 0},                  // automatic choice
                      Case{10, 30, 0}));                   // band wider than the interval

TEST(BandToeplitz, EveryPlannerEffortGivesTheDirectSum) {
  // MEASURE and PATIENT choose other algorithms than ESTIMATE; the product
  // must not depend on which (small lengths keep PATIENT's planning short).
  const auto row = decaying_row(10);
  const auto x = test::random_vector(300, 8);
  const auto want = direct_product(row, x);
  for (const auto effort : {FftPlanning::estimate, FftPlanning::measure, FftPlanning::patient}) {
    FftPlanCache plans(effort);
    const BandToeplitz t(row, x.size(), plans, 64);
    FftBuffer buf(t.block_length());
    std::vector<double> y(x.size());
    t.apply(x, y, buf);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(y[i], want[i], 1e-12) << to_string(effort) << " sample " << i;
  }
}

TEST(FftPlanning, NamesRoundTripAndAnUnknownOneIsRefusedByName) {
  for (const auto effort : {FftPlanning::estimate, FftPlanning::measure, FftPlanning::patient})
    EXPECT_EQ(fft_planning_from_string(to_string(effort)), effort);
  try {
    (void)fft_planning_from_string("exhaustive");
    FAIL() << "accepted an unknown effort";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("estimate | measure | patient"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exhaustive"), std::string::npos) << e.what();
  }
}

TEST(BandToeplitz, RejectsABlockLengthThatCannotHoldTheBand) {
  FftPlanCache plans;
  EXPECT_THROW(BandToeplitz(decaying_row(16), 100, plans, 32), std::invalid_argument);
  EXPECT_THROW(BandToeplitz(decaying_row(4), 100, plans, 48), std::invalid_argument);  // not a power of two
}

TEST(BandToeplitz, ChoosesBlocksThatKeepMostOfEachTransform) {
  // For λ = 2^13 and a long interval the flop model picks L = 2^16 … 2^17.
  const std::size_t l = BandToeplitz::choose_block_length(1'000'000, 8192);
  EXPECT_GE(l, std::size_t{1} << 16);
  EXPECT_LE(l, std::size_t{1} << 18);
  // A short interval fits in one transform.
  EXPECT_EQ(BandToeplitz::choose_block_length(100, 10), 128u);
}

TEST(BandToeplitz, PlansAreSharedPerLength) {
  FftPlanCache plans;
  const BandToeplitz a(decaying_row(8), 500, plans, 64), b(decaying_row(8), 900, plans, 64);
  EXPECT_EQ(&plans.get(64), &plans.get(64));
  EXPECT_EQ(a.block_length(), b.block_length());
}

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The wisdom file is replaced whole (a new file renamed over it), never
// rewritten in place: a reader that opened it before still reads what it
// opened, and no temporary is left beside it.
TEST(FftPlanCache, WisdomIsReplacedWholeNotRewrittenInPlace) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("wisdom_replace_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "w.wisdom";
  { FftPlanCache(FftPlanning::measure, file.string()).get(64); }
  const std::string first = file_text(file);
  ASSERT_FALSE(first.empty());
  std::ifstream opened_before(file);
  { FftPlanCache(FftPlanning::measure, file.string()).get(96); }  // more wisdom: a longer file
  EXPECT_NE(file_text(file), first);
  const std::string seen = {std::istreambuf_iterator<char>(opened_before), std::istreambuf_iterator<char>()};
  EXPECT_EQ(seen, first) << "the file was rewritten under an open reader";
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1) << "a temporary was left";
  fs::remove_all(dir);
}

// Several processes ending their plan caches at once (the processes of an MPI
// run) leave one valid wisdom file, whatever order their writes take.
TEST(FftPlanCache, WisdomWrittenByManyProcessesAtOnceStaysReadable) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("wisdom_race_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "w.wisdom").string();
  for (int round = 0; round < 3; ++round) {
    std::vector<pid_t> children;
    for (int c = 0; c < 4; ++c) {
      const pid_t pid = ::fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        {  // each process plans a different number of lengths: wisdom of different sizes
          FftPlanCache plans(FftPlanning::measure, file);
          for (int k = 0; k <= c + round; ++k) plans.get(std::size_t{32} << k);
        }
        ::_exit(0);
      }
      children.push_back(pid);
    }
    for (const pid_t pid : children) {
      int status = 0;
      ASSERT_EQ(::waitpid(pid, &status, 0), pid);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    EXPECT_NE(fftw_import_wisdom_from_filename(file.c_str()), 0) << "round " << round << ": unreadable wisdom";
    EXPECT_NO_THROW(FftPlanCache(FftPlanning::measure, file));
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1) << "a temporary was left";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mm
