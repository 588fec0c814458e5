#include "solver/deflation_guard.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solver/coarse_basis.hpp"

namespace mm {

DeflationGuard::DeflationGuard(const TwoLevel& m, const SystemMatrix& a) : m_(&m), a_(&a) {
  if (m.variant() != DeflationVariant::adef2)
    throw std::invalid_argument("DeflationGuard: only A-DEF2 keeps Zᵀ r = 0");
  const CoarseSpace& z = m.coarse_space();
  const std::size_t r = z.dim(), n = z.rows();
  // G = Zᵀ W Z: from Z_S's few entries a pixel, or one GEMM over a dense Z
  // (which TwoLevel made orthonormal: G = I to rounding).
  std::vector<double> g(r * r);
  if (z.is_sparse())
    g = z.sparse_gram_local(a.domain());
  else
    dense_gram_local(z.dense_values(), z.dense_values(), n, r, a.domain(), g);
  a.domain().comm().allreduce_sum(g);
  Eigen::MatrixXd gm = Eigen::Map<Eigen::MatrixXd>(g.data(), static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(r));
  gram_.emplace(0.5 * (gm + gm.transpose()));
  local_.resize(r + 1);
  step_.resize(n);
  product_.resize(n);
}

double DeflationGuard::drift(std::span<const double> r) const {
  const CoarseSpace& z = m_->coarse_space();
  const std::size_t dim = z.dim();
  const PixelDomain& domain = a_->domain();
  z.apply_transpose_local(r, domain, std::span<double>(local_).first(dim));
  local_[dim] = domain.local_dot(r, r);  // ‖r‖², shared pixels once, in the same reduction
  domain.comm().allreduce_sum(local_);
  s_ = Eigen::Map<const Eigen::VectorXd>(local_.data(), static_cast<Eigen::Index>(dim));
  const double total = local_[dim];
  if (!(total > 0)) return 0.0;
  const double q2 = s_.dot(gram_->solve(s_));
  return std::sqrt(std::max(0.0, q2) / total);
}

double DeflationGuard::restore(std::span<double> x, std::span<double> r, const Direction* last) const {
  const CoarseSpace& z = m_->coarse_space();
  const std::size_t dim = z.dim();
  // E⁻¹ is exact only to E's rounding times its condition number: repeat the
  // correction (iterative refinement, one A-product each) while the drift it
  // leaves is still above the threshold.
  double left = 0;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    const Eigen::VectorXd y = m_->coarse_solve(s_);
    z.apply(std::span<const double>(y.data(), dim), step_);
    a_->apply(step_, product_);
    for (std::size_t i = 0; i < r.size(); ++i) {
      x[i] += step_[i];
      r[i] -= product_[i];
    }
    left = drift(r);  // also refreshes s_ for the next pass
    if (left <= kThreshold) break;
  }
  if (!last) return left;  // the start: no direction yet
  // t = Zᵀ A p, then p −= Z E⁻¹ t (no A-product: A p is PCG's own).
  std::span<double> t = std::span<double>(local_).first(dim);
  z.apply_transpose_local(last->ap, a_->domain(), t);
  a_->domain().comm().allreduce_sum(t);
  const Eigen::VectorXd w = m_->coarse_solve(Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(dim)));
  std::fill(step_.begin(), step_.end(), 0.0);
  z.apply_add(std::span<const double>(w.data(), dim), step_);
  for (std::size_t i = 0; i < last->p.size(); ++i) last->p[i] -= step_[i];
  return left;
}

}  // namespace mm
