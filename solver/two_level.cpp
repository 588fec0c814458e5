#include "solver/two_level.hpp"

#include <chrono>
#include <stdexcept>

#include "solver/clock.hpp"

namespace mm {

std::string to_string(DeflationVariant v) { return v == DeflationVariant::adef1 ? "adef1" : "adef2"; }

std::unique_ptr<TwoLevel> TwoLevel::build(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a,
                                          DeflationVariant variant) {
  return std::unique_ptr<TwoLevel>(new TwoLevel(base, std::move(z), a, variant));
}

TwoLevel::TwoLevel(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a, DeflationVariant variant)
    : base_(&base), z_(std::move(z)), domain_(&a.domain()), variant_(variant) {
  const std::size_t n = z_.rows(), r = z_.dim();
  if (n != a.rows() || n != base.rows())
    throw std::invalid_argument("TwoLevel: coarse space of " + std::to_string(n) + " rows for a system of " +
                                std::to_string(a.rows()));
  if (r == 0) throw std::invalid_argument("TwoLevel: empty coarse space");
  const double t0 = now_s();
  az_.assign(n * r, 0.0);
  const InverseNoise& noise = a.noise();
  const double n_samples = static_cast<double>(a.pointing().n_samples());
  if (z_.is_sparse()) {
    // Column g's P z_g is non-zero only on samples whose pixel has an entry in
    // column g: multiply just the intervals holding such samples.
    const std::size_t k = noise.n_intervals();
    std::vector<std::vector<char>> active(r, std::vector<char>(k, 0));
    const auto pix = a.pointing().pixel_index();
    for (std::size_t j = 0; j < k; ++j)
      for (std::size_t t = noise.interval_begin(j); t < noise.interval_end(j); ++t)
        if (pix[t] >= 0)
          for (uint32_t g : z_.columns_of_pixel(static_cast<std::size_t>(pix[t]))) active[g][j] = 1;
    for (std::size_t g = 0; g < r; ++g) {
      const auto col = z_.column(g);
      a.apply_on_intervals(col, std::span<double>(az_).subspan(g * n, n), active[g]);
      for (std::size_t j = 0; j < k; ++j)
        if (active[g][j])
          setup_.az_a_products += static_cast<double>(noise.interval_end(j) - noise.interval_begin(j)) / n_samples;
    }
  } else {
    for (std::size_t g = 0; g < r; ++g) a.apply(z_.column(g), std::span<double>(az_).subspan(g * n, n));
    setup_.az_a_products = static_cast<double>(r);
  }
  const double t1 = now_s();
  setup_.az_s = t1 - t0;

  // E = Zᵀ A Z, each column's local part then one reduction of r² values.
  std::vector<double> e(r * r);
  for (std::size_t g = 0; g < r; ++g)
    z_.apply_transpose_local(std::span<const double>(az_).subspan(g * n, n), *domain_,
                             std::span<double>(e).subspan(g * r, r));
  domain_->comm().allreduce_sum(e);
  e_ = Eigen::Map<Eigen::MatrixXd>(e.data(), static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(r));
  e_ = 0.5 * (e_ + e_.transpose()).eval();  // symmetric in exact arithmetic
  e_solve_.emplace(e_);
  setup_.e_rank = static_cast<long>(e_solve_->rank());
  setup_.factor_s = now_s() - t1;
  work_.resize(n);
  coarse_.resize(2 * r);
}

void TwoLevel::apply_impl(std::span<const double> r, std::span<double> out) const {
  const std::size_t n = z_.rows(), dim = z_.dim();
  const auto rd = static_cast<Eigen::Index>(dim), nd = static_cast<Eigen::Index>(n);
  // A Z as an n × r column-major matrix: its products are single-pass GEMVs.
  const Eigen::Map<const Eigen::MatrixXd> az(az_.data(), nd, rd);
  std::span<double> c1(coarse_.data(), dim), c2(coarse_.data() + dim, dim);
  if (variant_ == DeflationVariant::adef1) {
    // e = E⁻¹ Zᵀ r;  out = M_BD (r − A Z e) + Z e
    z_.apply_transpose_local(r, *domain_, c1);
    domain_->comm().allreduce_sum(c1);
    const Eigen::VectorXd e = e_solve_->solve(Eigen::Map<const Eigen::VectorXd>(c1.data(), rd));
    Eigen::Map<Eigen::VectorXd>(work_.data(), nd) = Eigen::Map<const Eigen::VectorXd>(r.data(), nd) - az * e;
    base_->apply(work_, out);
    z_.apply_add(std::span<const double>(e.data(), dim), out);
    return;
  }
  // A-DEF2: y = M_BD r;  out = y + Z E⁻¹ (Zᵀ r − Zᵀ A y), with Zᵀ A = (A Z)ᵀ.
  base_->apply(r, out);
  weighted_transpose_product(az_, z_.dim(), out, *domain_, c1);
  z_.apply_transpose_local(r, *domain_, c2);
  domain_->comm().allreduce_sum(coarse_);  // both in one reduction
  Eigen::VectorXd rhs(rd);
  for (std::size_t g = 0; g < dim; ++g) rhs(static_cast<Eigen::Index>(g)) = c2[g] - c1[g];
  const Eigen::VectorXd e = e_solve_->solve(rhs);
  z_.apply_add(std::span<const double>(e.data(), dim), out);
}

}  // namespace mm
