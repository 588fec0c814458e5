#include "solver/inverse_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "tiny_problem.hpp"

namespace mm {
namespace {

TEST(InverseNoiseRow, WhiteNoiseGivesOneOverSigmaSquaredOnTheDiagonalOnly) {
  const double sigma2 = 8.8e-10, rate = 50;
  const auto psd = [&](double) { return sigma2 / rate; };
  const auto row = inverse_noise_row(psd, rate, 4096, {64, false});
  ASSERT_EQ(row.size(), 65u);
  EXPECT_NEAR(row[0], 1 / sigma2, 1e-9 / sigma2);
  for (std::size_t k = 1; k < row.size(); ++k) EXPECT_NEAR(row[k], 0.0, 1e-12 / sigma2) << "lag " << k;
}

TEST(InverseNoiseRow, IsTheInverseDftOfTheInversePsd) {
  // Against a direct cosine sum on the same M-point grid.
  const double rate = 10, fknee = 0.5;
  const std::size_t n = 200, lam = 20;
  const auto psd = [&](double f) { return test::one_over_f_psd(f, fknee); };
  const auto row = inverse_noise_row(psd, rate, n, {lam, false});
  std::size_t m = 1;
  while (m < std::max(n, 4 * lam)) m <<= 1;
  for (std::size_t k = 0; k <= lam; ++k) {
    double s = 0;
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t qq = q <= m / 2 ? q : m - q;
      const double f = static_cast<double>(qq) * rate / static_cast<double>(m);
      const double p = psd(f);
      const double inv = std::isinf(p) ? 0.0 : (1 / rate) / p;
      s += inv * std::cos(2 * std::numbers::pi * static_cast<double>(q * k) / static_cast<double>(m));
    }
    EXPECT_NEAR(row[k], s / static_cast<double>(m), 1e-12) << "lag " << k;
  }
}

TEST(InverseNoiseRow, OneOverFNoiseMakesTheConstantNearlyNull) {
  // t_samp / P(0) = 0, so the full row sums to ~0: N⁻¹ 1 ≈ 0 (paper eq. 10).
  const double rate = 10;
  const auto psd = [&](double f) { return test::one_over_f_psd(f, 1.0); };
  const auto row = inverse_noise_row(psd, rate, 1 << 14, {1 << 12, false});
  double sum = row[0];
  for (std::size_t k = 1; k < row.size(); ++k) sum += 2 * row[k];
  EXPECT_LT(std::abs(sum), 1e-3 * row[0]);
  EXPECT_LT(row[1], 0.0);  // anti-correlated neighbours
}

TEST(InverseNoiseRow, ApodizationMultipliesByTheGaussianWindow) {
  const auto psd = [&](double f) { return test::one_over_f_psd(f, 1.0); };
  const auto plain = inverse_noise_row(psd, 10, 1000, {50, false});
  const auto apod = inverse_noise_row(psd, 10, 1000, {50, true});
  EXPECT_DOUBLE_EQ(apod[0], plain[0]);
  for (std::size_t k : {1u, 10u, 25u, 50u}) {
    const double x = static_cast<double>(k) / 50.0;
    EXPECT_NEAR(apod[k], plain[k] * std::exp(-2 * x * x), 1e-15 * std::abs(plain[0]));
  }
}

TEST(InverseNoiseRow, BandIsCutToTheIntervalLength) {
  const auto psd = [&](double f) { return test::one_over_f_psd(f, 1.0); };
  EXPECT_EQ(inverse_noise_row(psd, 10, 5, {64, false}).size(), 5u);
}

TEST(InverseNoise, IsBlockDiagonalOverIntervals) {
  FftPlanCache plans;
  const std::vector<std::size_t> begin{0, 30, 31, 100};
  std::vector<std::vector<double>> rows;
  for (std::size_t j = 0; j < 3; ++j) {
    const double fk = 0.5 + static_cast<double>(j);
    rows.push_back(inverse_noise_row([&](double f) { return test::one_over_f_psd(f, fk); }, 10,
                                     begin[j + 1] - begin[j], {12, false}));
  }
  const InverseNoise n(begin, rows, plans);
  const Eigen::MatrixXd dense = test::dense_inverse_noise(n);
  const auto x = test::random_vector(100, 3);
  std::vector<double> y(100);
  n.apply(x, y);
  const Eigen::VectorXd want = dense * test::as_eigen(x);
  for (Eigen::Index i = 0; i < 100; ++i) EXPECT_NEAR(y[static_cast<std::size_t>(i)], want(i), 1e-12 * want.norm());
  EXPECT_DOUBLE_EQ(n.diagonal(1), rows[1][0]);
}

TEST(InverseNoise, RejectsInconsistentIntervals) {
  FftPlanCache plans;
  EXPECT_THROW(InverseNoise({0, 10}, {{1.0}, {1.0}}, plans), std::invalid_argument);
  EXPECT_THROW(InverseNoise({0, 10, 10}, {{1.0}, {1.0}}, plans), std::invalid_argument);
}

}  // namespace
}  // namespace mm
