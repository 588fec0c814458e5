#include "solver/coarse_solve.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mm {
namespace {

Eigen::MatrixXd random_spd(Eigen::Index r, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd g = Eigen::MatrixXd::Random(r, r);
  return g * g.transpose() + 0.1 * Eigen::MatrixXd::Identity(r, r);
}

TEST(CoarseSolve, PositiveDefiniteEIsSolvedExactly) {
  const Eigen::MatrixXd e = random_spd(6, 3);
  const CoarseSolve s(e);
  EXPECT_FALSE(s.pseudo_inverse());
  EXPECT_EQ(s.rank(), 6);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(6, -1.0, 2.0);
  EXPECT_LT((e * s.solve(b) - b).norm(), 1e-12 * b.norm());
}

TEST(CoarseSolve, SingularEIsPseudoInverted) {
  // E of Z = [z1, z2, z1]: rank 2, null vector (1, 0, −1).
  const Eigen::MatrixXd g = random_spd(2, 7);
  Eigen::MatrixXd t(3, 2);
  t << 1, 0, 0, 1, 1, 0;
  const Eigen::MatrixXd e = t * g * t.transpose();
  const CoarseSolve s(e);
  EXPECT_TRUE(s.pseudo_inverse());
  EXPECT_EQ(s.rank(), 2);
  const Eigen::VectorXd b(Eigen::Vector3d(0.3, -1.2, 0.8));
  const Eigen::MatrixXd pinv = e.completeOrthogonalDecomposition().pseudoInverse();
  EXPECT_LT((s.solve(b) - pinv * b).norm(), 1e-9 * (pinv * b).norm());
}

TEST(CoarseSolve, RejectsAnIndefiniteE) {
  Eigen::MatrixXd e = random_spd(4, 11);
  e(0, 0) = -10;
  EXPECT_THROW(CoarseSolve{e}, std::runtime_error);
}

TEST(CoarseSolve, RejectsAZeroE) { EXPECT_THROW(CoarseSolve{Eigen::MatrixXd::Zero(3, 3)}, std::runtime_error); }

}  // namespace
}  // namespace mm
