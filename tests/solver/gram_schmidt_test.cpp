#include "solver/gram_schmidt.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <numeric>

#include "tiny_problem.hpp"

namespace mm {
namespace {

// A domain of n_pixels × 3 values, with or without pixel weights, and an
// orthonormal basis of `count` vectors in its inner product.
struct Basis {
  SerialCommunicator comm;
  PixelDomain domain;
  std::vector<std::vector<double>> v;

  Basis(std::size_t n_pixels, std::size_t count, bool weighted)
      : domain(pixels(n_pixels), 3, comm, weighted ? weights(n_pixels) : std::vector<double>{}) {
    // Orthonormal in ⟨a, b⟩ = aᵀ W b: QR of W^½ X, then W^-½ Q.
    const auto n = static_cast<Eigen::Index>(domain.size());
    Eigen::MatrixXd x(n, static_cast<Eigen::Index>(count));
    for (std::size_t j = 0; j < count; ++j) x.col(static_cast<Eigen::Index>(j)) = test::as_eigen(test::random_vector(domain.size(), 100 + static_cast<unsigned>(j)));
    Eigen::VectorXd s(n);
    for (Eigen::Index i = 0; i < n; ++i) s(i) = std::sqrt(domain.weight(static_cast<std::size_t>(i) / 3));
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(s.asDiagonal() * x).householderQ() *
                              Eigen::MatrixXd::Identity(n, static_cast<Eigen::Index>(count));
    for (std::size_t j = 0; j < count; ++j) {
      const Eigen::VectorXd c = s.cwiseInverse().asDiagonal() * q.col(static_cast<Eigen::Index>(j));
      v.emplace_back(c.data(), c.data() + n);
    }
  }
  static std::vector<int64_t> pixels(std::size_t n) {
    std::vector<int64_t> p(n);
    std::iota(p.begin(), p.end(), 0);
    return p;
  }
  static std::vector<double> weights(std::size_t n) {
    std::vector<double> w(n);
    for (std::size_t p = 0; p < n; ++p) w[p] = 1.0 / static_cast<double>(1 + p % 3);
    return w;
  }
};

// Sizes that leave a partial last block of rows, weighted and not.
class OrthogonaliseTwice : public ::testing::TestWithParam<bool> {};

TEST_P(OrthogonaliseTwice, LeavesTOrthogonalAndReturnsItsProjection) {
  Basis b(1500, 40, GetParam());  // 4500 values: four full blocks and a partial one
  const std::vector<double> t0 = test::random_vector(b.domain.size(), 7);
  std::vector<double> t = t0, h(40, 0.0);
  const GramSchmidtResult r = orthogonalise_twice(b.v, 40, t, h, b.domain, element_weights(b.domain));
  EXPECT_NEAR(r.norm_before, std::sqrt(b.domain.dot(t0, t0)), 1e-12 * r.norm_before);
  EXPECT_NEAR(r.norm_after, std::sqrt(b.domain.dot(t, t)), 1e-12 * r.norm_after);
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_NEAR(b.domain.dot(t, b.v[i]), 0.0, 1e-13 * r.norm_before);
    EXPECT_NEAR(h[i], b.domain.dot(t0, b.v[i]), 1e-12 * r.norm_before);  // the coefficients of t0 in the basis
  }
  // t0 = t + V h, value by value.
  for (std::size_t k = 0; k < t.size(); ++k) {
    double rebuilt = t[k];
    for (std::size_t i = 0; i < 40; ++i) rebuilt += h[i] * b.v[i][k];
    ASSERT_NEAR(rebuilt, t0[k], 1e-12 * r.norm_before);
  }
}

// A vector almost in the span (what a converging Ritz vector makes of the
// next Krylov vector): one classical pass leaves it far from orthogonal, the
// second pass restores orthogonality to working precision.
TEST_P(OrthogonaliseTwice, KeepsOrthogonalityWhenTIsAlmostInTheSpan) {
  Basis b(1000, 30, GetParam());
  std::vector<double> t = test::random_vector(b.domain.size(), 9);
  std::vector<double> h(30, 0.0);
  for (auto& x : t) x *= 1e-9;
  for (std::size_t i = 0; i < 30; ++i)
    for (std::size_t k = 0; k < t.size(); ++k) t[k] += static_cast<double>(i + 1) * b.v[i][k];
  const GramSchmidtResult r = orthogonalise_twice(b.v, 30, t, h, b.domain, element_weights(b.domain));
  ASSERT_GT(r.norm_after, 0.0);
  EXPECT_LT(r.norm_after, 1e-7 * r.norm_before);
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_NEAR(b.domain.dot(t, b.v[i]) / r.norm_after, 0.0, 1e-12) << "basis vector " << i;
    EXPECT_NEAR(h[i], static_cast<double>(i + 1), 1e-6);
  }
}

TEST_P(OrthogonaliseTwice, AddsToTheCoefficientsAlreadyThere) {
  Basis b(300, 5, GetParam());
  std::vector<double> t = test::random_vector(b.domain.size(), 3), t2 = t;
  std::vector<double> h(5, 0.0), h2(5, 10.0);
  orthogonalise_twice(b.v, 5, t, h, b.domain, element_weights(b.domain));
  orthogonalise_twice(b.v, 5, t2, h2, b.domain, element_weights(b.domain));
  for (std::size_t i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(h2[i], h[i] + 10.0);
}

INSTANTIATE_TEST_SUITE_P(Weights, OrthogonaliseTwice, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "weighted" : "unweighted"; });

TEST(ElementWeights, RepeatEachPixelsWeightOverItsStokesValues) {
  SerialCommunicator comm;
  EXPECT_TRUE(element_weights(PixelDomain({0, 1}, 3, comm)).empty());
  const auto w = element_weights(PixelDomain({0, 1}, 3, comm, {0.5, 0.25}));
  EXPECT_EQ(w, (std::vector<double>{0.5, 0.5, 0.5, 0.25, 0.25, 0.25}));
}

}  // namespace
}  // namespace mm
