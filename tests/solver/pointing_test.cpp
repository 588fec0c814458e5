#include "solver/pointing.hpp"

#include <gtest/gtest.h>

#include "tiny_problem.hpp"

namespace mm {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

class PointingAdjoint : public ::testing::TestWithParam<int> {};

TEST_P(PointingAdjoint, SatisfiesPxDotYEqualsXDotPtY) {
  const int ns = GetParam();
  const auto d = test::tiny_data({300}, 40, 1);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, ns, d.n_sky);
  const auto x = test::random_vector(p.cols(), 2), y = test::random_vector(p.rows(), 3);
  std::vector<double> px(p.rows()), pty(p.cols());
  p.apply(x, px);
  p.apply_transpose(y, pty);
  EXPECT_NEAR(dot(px, y), dot(x, pty), 1e-12 * std::sqrt(dot(px, px) * dot(y, y)));
}

TEST_P(PointingAdjoint, MatchesTheDenseMatrix) {
  const int ns = GetParam();
  const auto d = test::tiny_data({120}, 25, 4);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, ns, d.n_sky);
  const Eigen::MatrixXd dense = test::dense_pointing(p);
  // Rows of the dense twin are built from the stored weights: check them against ψ.
  for (std::size_t t = 0; t < p.rows(); ++t) {
    const auto r = static_cast<Eigen::Index>(t);
    EXPECT_DOUBLE_EQ(dense.row(r).sum(), ns == 1 ? 1.0 : 1 + std::cos(2 * d.psi[t]) + std::sin(2 * d.psi[t]));
  }
  const auto x = test::random_vector(p.cols(), 5);
  std::vector<double> px(p.rows());
  p.apply(x, px);
  const Eigen::VectorXd want = dense * test::as_eigen(x);
  for (std::size_t t = 0; t < p.rows(); ++t) EXPECT_NEAR(px[t], want(static_cast<Eigen::Index>(t)), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(IAndIqu, PointingAdjoint, ::testing::Values(1, 3));

TEST(Pointing, CompressesToObservedPixelsInAscendingOrder) {
  const std::vector<int64_t> sky{9, 3, 3, 7, 9};
  const std::vector<double> psi(5, 0.0);
  const Pointing p = Pointing::build(sky, psi, 1, 12);
  EXPECT_EQ(p.sky_pixels(), (std::vector<int64_t>{3, 7, 9}));
  const std::vector<int32_t> want{2, 0, 0, 1, 2};
  EXPECT_TRUE(std::equal(want.begin(), want.end(), p.pixel_index().begin()));
}

TEST(Pointing, RejectsPixelsOutsideTheMap) {
  const std::vector<int64_t> sky{0, 12};
  const std::vector<double> psi(2, 0.0);
  EXPECT_THROW(Pointing::build(sky, psi, 1, 12), std::invalid_argument);
  EXPECT_THROW(Pointing::build(sky, std::vector<double>(1), 3, 13), std::invalid_argument);
}

TEST(Pointing, RemovedPixelsGetZeroRowsAndTheRestAreRenumbered) {
  const std::vector<int64_t> sky{1, 2, 3, 2};
  const std::vector<double> psi(4, 0.0);
  Pointing p = Pointing::build(sky, psi, 1, 4);
  const std::vector<char> drop{0, 1, 0};  // drop sky pixel 2
  p.remove_pixels(drop);
  EXPECT_EQ(p.sky_pixels(), (std::vector<int64_t>{1, 3}));
  const std::vector<double> x{10, 30};
  std::vector<double> tod(4);
  p.apply(x, tod);
  EXPECT_EQ(tod, (std::vector<double>{10, 0, 30, 0}));
}

TEST(Pointing, ChecksOperandSizes) {
  const auto d = test::tiny_data({50}, 10, 1);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  std::vector<double> x(p.cols() + 1), y(p.rows());
  EXPECT_THROW(p.apply(x, y), std::invalid_argument);
}

}  // namespace
}  // namespace mm
