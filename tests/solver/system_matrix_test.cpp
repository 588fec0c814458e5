#include "solver/system_matrix.hpp"

#include <gtest/gtest.h>

#include "tiny_problem.hpp"

namespace mm {
namespace {

struct Case {
  int n_stokes;
  std::vector<std::size_t> lengths;
  std::size_t lambda, block;
  int threads;
};

class SystemMatrixProduct : public ::testing::TestWithParam<Case> {};

TEST_P(SystemMatrixProduct, MatchesDensePtNinvP) {
  const auto& c = GetParam();
  test::TinyProblem pb(c.lengths, 30, c.n_stokes, c.lambda, c.threads, c.block);
  const Eigen::MatrixXd dense = pb.dense_a();
  const auto x = test::random_vector(pb.a->cols(), 9);
  std::vector<double> y(pb.a->rows());
  pb.a->apply(x, y);
  const Eigen::VectorXd want = dense * test::as_eigen(x);
  for (Eigen::Index i = 0; i < want.size(); ++i)
    ASSERT_NEAR(y[static_cast<std::size_t>(i)], want(i), 1e-11 * want.norm()) << "entry " << i;
}

TEST_P(SystemMatrixProduct, RightHandSideIsPtNinvD) {
  const auto& c = GetParam();
  test::TinyProblem pb(c.lengths, 30, c.n_stokes, c.lambda, c.threads, c.block);
  const auto d = test::random_vector(pb.pointing->n_samples(), 4);
  std::vector<double> b(pb.a->rows());
  pb.a->rhs(d, b);
  const Eigen::VectorXd want =
      test::dense_pointing(*pb.pointing).transpose() * test::dense_inverse_noise(*pb.noise) * test::as_eigen(d);
  for (Eigen::Index i = 0; i < want.size(); ++i)
    ASSERT_NEAR(b[static_cast<std::size_t>(i)], want(i), 1e-11 * want.norm());
}

INSTANTIATE_TEST_SUITE_P(
    Problems, SystemMatrixProduct,
    ::testing::Values(Case{3, {400}, 16, 64, 1},              // one interval, many FFT blocks
                      Case{3, {150, 97, 230}, 24, 0, 1},      // several intervals, automatic blocks
                      Case{1, {150, 97, 230}, 24, 64, 1},     // total intensity
                      Case{3, {150, 97, 230}, 10, 32, 2},     // two threads
                      Case{3, {40, 300}, 0, 0, 1}));          // white noise: diagonal N⁻¹

TEST(SystemMatrix, IsSymmetric) {
  test::TinyProblem pb({500, 200}, 40, 3, 30);
  const auto x = test::random_vector(pb.a->cols(), 1), y = test::random_vector(pb.a->cols(), 2);
  std::vector<double> ax(x.size()), ay(y.size());
  pb.a->apply(x, ax);
  pb.a->apply(y, ay);
  EXPECT_NEAR(pb.domain->dot(ax, y), pb.domain->dot(x, ay), 1e-12 * std::abs(pb.domain->dot(ax, y)));
}

TEST(SystemMatrix, ThreadCountDoesNotChangeTheProductBeyondRoundOff) {
  test::TinyProblem one({3000, 2000}, 60, 3, 40, 1, 256), two({3000, 2000}, 60, 3, 40, 2, 256);
  const auto x = test::random_vector(one.a->cols(), 3);
  std::vector<double> y1(x.size()), y2(x.size());
  one.a->apply(x, y1);
  two.a->apply(x, y2);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(y1[i], y2[i], 1e-12 * std::abs(y1[i]) + 1e-14);
}

TEST(SystemMatrix, TimingSplitsTheProductIntoItsParts) {
  test::TinyProblem pb({5000}, 60, 3, 40);
  pb.a->set_timing(true);
  const auto x = test::random_vector(pb.a->cols(), 3);
  std::vector<double> y(x.size());
  pb.a->apply(x, y);
  pb.a->apply(x, y);
  const auto& t = pb.a->timings();
  EXPECT_EQ(t.products, 2u);
  EXPECT_GT(t.depoint_s, 0);
  EXPECT_GT(t.fft_s, 0);
  EXPECT_GT(t.point_s, 0);
}

}  // namespace
}  // namespace mm
