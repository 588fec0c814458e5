#pragma once
// Eigenpairs of a symmetric tridiagonal matrix T (m × m), for the Lanczos
// tridiagonal of PCG (ritz.hpp): all eigenvalues, but eigenvectors only for
// the few that are kept. The dense route (QR with the rotations accumulated)
// costs O(m³) whatever is kept, which at m ≈ 600 outweighs forming Z_D itself;
// inverse iteration costs O(m) per eigenvector (LAPACK's dstein does the
// same: Wilkinson, The Algebraic Eigenvalue Problem, chapter 9).
#include <Eigen/Dense>
#include <vector>

namespace mm {

// diag: (m) the diagonal, sub: (m − 1) the sub-diagonal. Ascending.
Eigen::VectorXd tridiagonal_eigenvalues(const Eigen::VectorXd& diag, const Eigen::VectorXd& sub);

// Unit eigenvectors for the given eigenvalues of T (each one of
// tridiagonal_eigenvalues' values, ascending), one per column. Eigenvalues
// closer than 1e-3 ‖T‖ form a cluster whose vectors are orthogonalised
// against one another, so that repeated values get independent vectors.
Eigen::MatrixXd tridiagonal_eigenvectors(const Eigen::VectorXd& diag, const Eigen::VectorXd& sub,
                                         const std::vector<double>& values);

}  // namespace mm
