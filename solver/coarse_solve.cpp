#include "solver/coarse_solve.hpp"

#include <stdexcept>
#include <string>

namespace mm {

InverseSqrtBasis inverse_sqrt_basis(const Eigen::MatrixXd& s, double floor) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s);
  if (eig.info() != Eigen::Success) throw std::runtime_error("inverse_sqrt_basis: eigen-decomposition failed");
  const Eigen::VectorXd& values = eig.eigenvalues();  // ascending
  const Eigen::Index r = values.size();
  if (r == 0 || !(values(r - 1) > 0)) return {Eigen::MatrixXd(r, 0), r};
  Eigen::Index first = 0;
  while (values(first) <= floor * values(r - 1)) ++first;
  const Eigen::Index kept = r - first;
  return {eig.eigenvectors().rightCols(kept) * values.tail(kept).cwiseSqrt().cwiseInverse().asDiagonal(), first};
}

CoarseSolve::CoarseSolve(const Eigen::MatrixXd& e) {
  const Eigen::Index r = e.rows();
  if (r == 0 || e.cols() != r) throw std::invalid_argument("CoarseSolve: E must be square and non-empty");
  // The LDLᵀ factorisation (r³/3 flops) serves whenever its pivots are safely
  // positive; only a (nearly) singular E pays for the eigen-decomposition.
  ldlt_.compute(e);
  if (ldlt_.info() == Eigen::Success && ldlt_.isPositive()) {
    const Eigen::VectorXd d = ldlt_.vectorD();
    if (d.minCoeff() > null_tolerance * d.maxCoeff()) {
      rank_ = r;
      return;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(e);
  if (eig.info() != Eigen::Success) throw std::runtime_error("CoarseSolve: eigen-decomposition of E failed");
  const Eigen::VectorXd& values = eig.eigenvalues();  // ascending
  const double top = values(r - 1);
  if (!(top > 0)) throw std::runtime_error("CoarseSolve: E = Zᵀ A Z has no positive eigenvalue (null coarse space?)");
  const double floor = null_tolerance * top;
  if (values(0) < -1e3 * floor)
    throw std::runtime_error("CoarseSolve: E = Zᵀ A Z has the negative eigenvalue " + std::to_string(values(0)) +
                             " (largest " + std::to_string(top) + "): A is not positive definite on range(Z)");
  Eigen::Index first = 0;
  while (values(first) <= floor) ++first;
  rank_ = r - first;
  use_pinv_ = true;
  v_ = eig.eigenvectors().rightCols(rank_);
  inv_values_ = values.tail(rank_).cwiseInverse();
}

Eigen::VectorXd CoarseSolve::solve(const Eigen::VectorXd& rhs) const {
  if (!use_pinv_) return ldlt_.solve(rhs);
  return v_ * inv_values_.cwiseProduct(v_.transpose() * rhs);
}

}  // namespace mm
