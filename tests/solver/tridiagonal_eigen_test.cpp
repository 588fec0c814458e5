#include "solver/tridiagonal_eigen.hpp"

#include <gtest/gtest.h>

#include <random>

namespace mm {
namespace {

Eigen::MatrixXd dense(const Eigen::VectorXd& d, const Eigen::VectorXd& e) {
  Eigen::MatrixXd t = d.asDiagonal();
  for (Eigen::Index i = 0; i < e.size(); ++i) t(i, i + 1) = t(i + 1, i) = e(i);
  return t;
}

// Checks T y = λ y and YᵀY = I for the eigenvectors of the given values.
void expect_eigenpairs(const Eigen::VectorXd& d, const Eigen::VectorXd& e, const std::vector<double>& values) {
  const Eigen::MatrixXd t = dense(d, e);
  const Eigen::MatrixXd y = tridiagonal_eigenvectors(d, e, values);
  const double scale = t.norm();
  for (std::size_t j = 0; j < values.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    EXPECT_LT((t * y.col(jj) - values[j] * y.col(jj)).norm(), 1e-10 * scale) << "pair " << j;
  }
  EXPECT_LT((y.transpose() * y - Eigen::MatrixXd::Identity(y.cols(), y.cols())).norm(), 1e-8);
}

// A random m × m tridiagonal: its diagonal d and sub-diagonal e, standard normal entries.
void random_tridiagonal(unsigned seed, Eigen::Index m, Eigen::VectorXd& d, Eigen::VectorXd& e) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  d.resize(m), e.resize(m - 1);
  for (auto& x : d) x = g(rng);
  for (auto& x : e) x = g(rng);
}

TEST(TridiagonalEigen, ValuesMatchTheDenseSolver) {
  Eigen::VectorXd d, e;
  random_tridiagonal(4, 80, d, e);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ref(dense(d, e));
  EXPECT_LT((tridiagonal_eigenvalues(d, e) - ref.eigenvalues()).norm(), 1e-12 * ref.eigenvalues().norm());
}

TEST(TridiagonalEigen, InverseIterationGivesOrthonormalEigenvectorsOfARandomMatrix) {
  Eigen::VectorXd d, e;
  random_tridiagonal(5, 200, d, e);
  const Eigen::VectorXd v = tridiagonal_eigenvalues(d, e);
  std::vector<double> some;
  for (Eigen::Index i = 0; i < v.size(); i += 7) some.push_back(v(i));
  expect_eigenpairs(d, e, some);
  expect_eigenpairs(d, e, std::vector<double>(v.data(), v.data() + v.size()));  // all of them
}

TEST(TridiagonalEigen, ClustersAndRepeatedValuesGetIndependentVectors) {
  // Wilkinson's W21+: pairs of eigenvalues equal to many digits.
  Eigen::VectorXd d(21), e = Eigen::VectorXd::Ones(20);
  for (int i = 0; i < 21; ++i) d(i) = std::abs(10 - i);
  const Eigen::VectorXd v = tridiagonal_eigenvalues(d, e);
  expect_eigenpairs(d, e, std::vector<double>(v.data() + 10, v.data() + 21));  // the top ten are in pairs
  // A reducible matrix (a zero off-diagonal): the value 2 twice, exactly.
  Eigen::VectorXd d2(4), e2(3);
  d2 << 2, 2, 5, 7;
  e2 << 0, 0, 1;
  const Eigen::VectorXd v2 = tridiagonal_eigenvalues(d2, e2);
  expect_eigenpairs(d2, e2, std::vector<double>(v2.data(), v2.data() + 4));
}

}  // namespace
}  // namespace mm
