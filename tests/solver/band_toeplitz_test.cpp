#include "solver/band_toeplitz.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

}  // namespace
}  // namespace mm
