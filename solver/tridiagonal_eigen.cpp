#include "solver/tridiagonal_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mm {

Eigen::VectorXd tridiagonal_eigenvalues(const Eigen::VectorXd& diag, const Eigen::VectorXd& sub) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
  eig.computeFromTridiagonal(diag, sub, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) throw std::runtime_error("tridiagonal_eigenvalues: QR did not converge");
  return eig.eigenvalues();
}

namespace {

// LU with partial pivoting of T − λ I (tridiagonal): U has two
// super-diagonals, L one multiplier per column and a swap flag. A zero pivot
// is replaced by a tiny one, as in inverse iteration one wants (T − λ I) x = b
// solved even when λ is an exact eigenvalue: the solution then grows along
// the eigenvector, which is the point.
struct ShiftedLu {
  Eigen::VectorXd u0, u1, u2, mult;
  std::vector<char> swapped;

  ShiftedLu(const Eigen::VectorXd& d, const Eigen::VectorXd& e, double lambda, double tiny) {
    const Eigen::Index m = d.size();
    u0.resize(m), u1 = Eigen::VectorXd::Zero(m), u2 = Eigen::VectorXd::Zero(m), mult = Eigen::VectorXd::Zero(m);
    swapped.assign(static_cast<std::size_t>(m), 0);
    // Row i of the working matrix: (a, b, c) at columns i, i+1, i+2.
    double a = d(0) - lambda, b = m > 1 ? e(0) : 0.0;
    for (Eigen::Index i = 0; i + 1 < m; ++i) {
      const double below_a = e(i), below_b = d(i + 1) - lambda, below_c = i + 2 < m ? e(i + 1) : 0.0;
      if (std::abs(below_a) > std::abs(a)) {  // swap rows i and i+1
        swapped[static_cast<std::size_t>(i)] = 1;
        u0(i) = below_a, u1(i) = below_b, u2(i) = below_c;
        const double l = a / below_a;
        mult(i) = l;
        a = b - l * below_b;
        b = -l * below_c;
      } else {
        if (a == 0) a = tiny;
        u0(i) = a, u1(i) = b, u2(i) = 0.0;
        const double l = below_a / a;
        mult(i) = l;
        a = below_b - l * b;
        b = below_c;
      }
    }
    u0(m - 1) = a == 0 ? tiny : a;
  }

  // Solves (T − λ I) x = rhs in place.
  void solve(Eigen::VectorXd& x) const {
    const Eigen::Index m = x.size();
    for (Eigen::Index i = 0; i + 1 < m; ++i) {
      if (swapped[static_cast<std::size_t>(i)]) std::swap(x(i), x(i + 1));
      x(i + 1) -= mult(i) * x(i);
    }
    for (Eigen::Index i = m - 1; i >= 0; --i) {
      double s = x(i);
      if (i + 1 < m) s -= u1(i) * x(i + 1);
      if (i + 2 < m) s -= u2(i) * x(i + 2);
      x(i) = s / u0(i);
    }
  }
};

}  // namespace

Eigen::MatrixXd tridiagonal_eigenvectors(const Eigen::VectorXd& diag, const Eigen::VectorXd& sub,
                                         const std::vector<double>& values) {
  const Eigen::Index m = diag.size();
  if (sub.size() != std::max<Eigen::Index>(m - 1, 0))
    throw std::invalid_argument("tridiagonal_eigenvectors: the sub-diagonal must have m − 1 entries");
  Eigen::MatrixXd y(m, static_cast<Eigen::Index>(values.size()));
  if (m == 0 || values.empty()) return y;
  double norm = 0;  // ‖T‖₁ (an upper bound of the 2-norm)
  for (Eigen::Index i = 0; i < m; ++i)
    norm = std::max(norm, std::abs(diag(i)) + (i > 0 ? std::abs(sub(i - 1)) : 0.0) + (i + 1 < m ? std::abs(sub(i)) : 0.0));
  if (norm == 0) norm = 1;
  const double eps = std::numeric_limits<double>::epsilon();
  const double cluster_gap = 1e-3 * norm;
  Eigen::Index cluster_start = 0;
  for (std::size_t j = 0; j < values.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    double lambda = values[j];
    if (j > 0 && std::abs(lambda - values[j - 1]) >= cluster_gap) cluster_start = jj;
    // Members of a cluster are perturbed apart, as dstein does, so that each
    // solve is not with the very same matrix.
    if (j > 0 && jj > cluster_start && lambda <= values[j - 1] + 10 * eps * norm) lambda = values[j - 1] + 10 * eps * norm;
    const ShiftedLu lu(diag, sub, lambda, eps * norm);
    // A start with a component along every eigenvector (not a multiple of e_1,
    // whose last components may vanish in floating point).
    Eigen::VectorXd x(m);
    for (Eigen::Index i = 0; i < m; ++i) x(i) = 1.0 + 0.37 * std::sin(0.7 * static_cast<double>(i + 3 * j + 1));
    for (int it = 0; it < 4; ++it) {
      lu.solve(x);
      for (Eigen::Index c = cluster_start; c < jj; ++c) x -= y.col(c).dot(x) * y.col(c);
      x /= x.norm();
    }
    y.col(jj) = x;
  }
  return y;
}

}  // namespace mm
