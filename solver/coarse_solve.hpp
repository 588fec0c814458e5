#pragma once
// E⁻¹ for the two-level preconditioners, E = Zᵀ A Z (r × r, symmetric).
//
// E is positive definite when the columns of Z are independent. They need not
// be: with the slow polariser a circle's repetitions are separate stationary
// intervals observing exactly the same pixels with the same hit fractions, so
// their a priori columns coincide. Then E is singular and its pseudo-inverse
// E⁺ is used instead: Z E⁺ Zᵀ is still the A-orthogonal projector's core onto
// range(Z), so M_2lvl A Z = Z and the deflation are unchanged; only the
// redundant columns carry no extra information.
#include <Eigen/Dense>

namespace mm {

// For a symmetric positive semi-definite S (r × r): B = V_k Λ_k^{-1/2} over
// the eigenpairs with λ > floor · λ_max, so that Bᵀ S B = I; dropped counts
// the others. Empty (r × 0, dropped = r) when λ_max ≤ 0. The two-level set-up
// uses it to make a dense Z orthonormal (coarse_basis.hpp) and to measure the
// coarse gain in E's metric (coarse_gain.hpp).
struct InverseSqrtBasis {
  Eigen::MatrixXd b;
  Eigen::Index dropped = 0;
};
InverseSqrtBasis inverse_sqrt_basis(const Eigen::MatrixXd& s, double floor);

class CoarseSolve {
 public:
  // Relative size, against E's largest eigenvalue, below which an eigenvalue
  // counts as zero (E's entries carry rounding of about 1e-16 of that).
  static constexpr double null_tolerance = 1e-12;

  // e: (r × r) symmetric. Throws if E has no positive direction or a clearly
  // negative eigenvalue (A not positive definite on range(Z)).
  explicit CoarseSolve(const Eigen::MatrixXd& e);

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;  // E⁻¹ rhs, or E⁺ rhs
  Eigen::Index rank() const { return rank_; }               // r when E is positive definite
  bool pseudo_inverse() const { return use_pinv_; }

 private:
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  bool use_pinv_ = false;
  Eigen::MatrixXd v_;          // (r × rank) eigenvectors of the kept eigenvalues
  Eigen::VectorXd inv_values_; // (rank) their inverses
  Eigen::Index rank_ = 0;
};

}  // namespace mm
