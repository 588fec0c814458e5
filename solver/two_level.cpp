#include "solver/two_level.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "solver/clock.hpp"
#include "solver/coarse_basis.hpp"

namespace mm {

std::string to_string(DeflationVariant v) { return v == DeflationVariant::adef1 ? "adef1" : "adef2"; }

std::string to_string(CoarseStorage s) {
  switch (s) {
    case CoarseStorage::automatic: return "auto";
    case CoarseStorage::float32: return "float32";
    case CoarseStorage::float64: return "float64";
  }
  return "unknown";
}

CoarseStorage coarse_storage_from_string(const std::string& s) {
  if (s == "auto") return CoarseStorage::automatic;
  if (s == "float32") return CoarseStorage::float32;
  if (s == "float64") return CoarseStorage::float64;
  throw std::invalid_argument("expected auto | float32 | float64");
}


std::unique_ptr<TwoLevel> TwoLevel::build(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a,
                                          DeflationVariant variant, CoarseStorage storage) {
  return std::unique_ptr<TwoLevel>(new TwoLevel(base, std::move(z), a, variant, storage, std::nullopt));
}

std::unique_ptr<TwoLevel> TwoLevel::build_with_products(const BlockDiagonal& base, CoarseSpace z, std::vector<double> az,
                                                        const SystemMatrix& a, DeflationVariant variant,
                                                        CoarseStorage storage) {
  if (az.size() != z.rows() * z.dim())
    throw std::invalid_argument("TwoLevel: A Z of " + std::to_string(az.size()) + " values for " +
                                std::to_string(z.rows()) + " × " + std::to_string(z.dim()));
  return std::unique_ptr<TwoLevel>(new TwoLevel(base, std::move(z), a, variant, storage, std::move(az)));
}

TwoLevel::TwoLevel(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a, DeflationVariant variant,
                   CoarseStorage storage, std::optional<std::vector<double>> az)
    : base_(&base), z_(std::move(z)), domain_(&a.domain()), variant_(variant) {
  const std::size_t n = z_.rows();
  std::size_t r = z_.dim();
  if (n != a.rows() || n != base.rows())
    throw std::invalid_argument("TwoLevel: coarse space of " + std::to_string(n) + " rows for a system of " +
                                std::to_string(a.rows()));
  if (r == 0) throw std::invalid_argument("TwoLevel: empty coarse space");
  const double t0 = now_s();
  // A dense Z (Ritz vectors) is made orthonormal and loses its nearly
  // dependent directions first (coarse_basis.hpp): E is then as well
  // conditioned as A is on range(Z).
  if (!z_.is_sparse()) {
    setup_.dropped_columns = orthonormalise(z_, az ? &*az : nullptr, *domain_);
    r = z_.dim();
  }
  const InverseNoise& noise = a.noise();
  const double n_samples = static_cast<double>(a.pointing().n_samples());
  // Whether A Z is given must not depend on this process's share: a process
  // holding no pixels has an empty A Z and must still skip the products.
  if (az) {  // given: build_with_products
    correction_ = std::move(*az);
  } else if (z_.is_sparse()) {
    correction_.assign(n * r, 0.0);  // holds A Z until E is formed, then C = Z − M_BD A Z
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
      a.apply_on_intervals(col, std::span<double>(correction_).subspan(g * n, n), active[g]);
      for (std::size_t j = 0; j < k; ++j)
        if (active[g][j])
          setup_.az_a_products += static_cast<double>(noise.interval_end(j) - noise.interval_begin(j)) / n_samples;
    }
  } else {
    correction_.assign(n * r, 0.0);
    for (std::size_t g = 0; g < r; ++g) a.apply(z_.column(g), std::span<double>(correction_).subspan(g * n, n));
    setup_.az_a_products = static_cast<double>(r);
  }
  const double t1 = now_s();
  setup_.az_s = t1 - t0;

  // E = Zᵀ A Z, the local part then one reduction of r² values.
  std::vector<double> e(r * r);
  if (z_.is_sparse()) {
    for (std::size_t g = 0; g < r; ++g)
      z_.apply_transpose_local(std::span<const double>(correction_).subspan(g * n, n), *domain_,
                               std::span<double>(e).subspan(g * r, r));
  } else {
    dense_gram_local(z_.dense_values(), correction_, n, r, *domain_, e);
  }
  domain_->comm().allreduce_sum(e);
  e_ = Eigen::Map<Eigen::MatrixXd>(e.data(), static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(r));
  e_ = 0.5 * (e_ + e_.transpose()).eval();  // symmetric in exact arithmetic
  e_solve_.emplace(e_);
  setup_.e_rank = static_cast<long>(e_solve_->rank());
  // γ from F = Zᵀ M_BD⁻¹ Z (one more r² reduction), for the storage rule
  // and runs.tsv.
  Eigen::MatrixXd f = block_gram_local(z_, base, *domain_);
  domain_->comm().allreduce_sum(std::span<double>(f.data(), r * r));
  setup_.coarse_gain = coarse_gain(e_, f);
  storage_ = resolve_storage(storage);
  setup_.factor_s = now_s() - t1;

  // C = Z − M_BD A Z, overwriting A Z: with it both variants need one pass
  // over an n × r matrix and one over Z per application instead of three
  // (A-DEF1: M_BD r + C E⁻¹ Zᵀ r; A-DEF2: M_BD r + Z E⁻¹ Cᵀ r, since M_BD is
  // symmetric). No cancellation: M_BD A z = λ z − … with λ small on the
  // columns deflation is for, so C ≈ (1 − λ) Z.
  const double t2 = now_s();
  std::vector<double> mbd_az(n);
  for (std::size_t g = 0; g < r; ++g) {
    const std::span<double> col = std::span<double>(correction_).subspan(g * n, n);
    base.apply(col, mbd_az);
    const auto zg = z_.column(g);
    for (std::size_t i = 0; i < n; ++i) col[i] = zg[i] - mbd_az[i];
  }
  if (storage_ == CoarseStorage::float32) {
    correction_f_ = FloatColumns(correction_, n, r);
    std::vector<double>().swap(correction_);
    // A-DEF2 adds Z E⁻¹ Cᵀ r to every step: a rounded Z would add its
    // rounding too, and with it drift to Zᵀ r (float32 Z_D moved counts by
    // up to 7 % on the battery), so Z stays in double there. A-DEF1 reads Z
    // in its transpose product only.
    if (!z_.is_sparse() && variant_ == DeflationVariant::adef1) {
      z_f_ = FloatColumns(n, r);
      for (std::size_t g = 0; g < r; ++g) z_f_.set_column(g, z_.column(g));
    }
    if (!domain_->is_unweighted()) weighted_.resize(n);
  }
  setup_.correction_s = now_s() - t2;
  coarse_.resize(r);
}

CoarseStorage TwoLevel::resolve_storage(CoarseStorage asked) {
  if (asked != CoarseStorage::automatic) {
    setup_.storage_reason = "asked for";
    return asked;
  }
  const double u = 0x1p-24;  // float32's unit round-off
  const double bound = u * setup_.coarse_gain * std::sqrt(static_cast<double>(z_.dim()));
  char why[160];
  if (z_.dim() < kFloat32MinDim) {
    std::snprintf(why, sizeof why, "dim Z %zu < %zu", z_.dim(), kFloat32MinDim);
    setup_.storage_reason = why;
    return CoarseStorage::float64;
  }
  const double limit = variant_ == DeflationVariant::adef2 ? kFloat32LimitAdef2 : kFloat32LimitAdef1;
  const bool fits = bound <= limit;
  std::snprintf(why, sizeof why, "u*gain*sqrt(dim Z) = %.2g %s %.0e (%s)", bound, fits ? "<=" : ">", limit,
                to_string(variant_).c_str());
  setup_.storage_reason = why;
  return fits ? CoarseStorage::float32 : CoarseStorage::float64;
}

std::vector<double> TwoLevel::correction_column(std::size_t j) const {
  const std::size_t n = z_.rows();
  if (storage_ == CoarseStorage::float64)
    return {correction_.begin() + static_cast<std::ptrdiff_t>(j * n),
            correction_.begin() + static_cast<std::ptrdiff_t>((j + 1) * n)};
  std::vector<double> e(z_.dim(), 0.0), out(n, 0.0);
  e[j] = 1.0;
  correction_f_.add_product(e, out);
  return out;
}

std::vector<double> TwoLevel::deflated_start(std::span<const double> b) const {
  const std::size_t dim = z_.dim();
  std::vector<double> c(dim), x(z_.rows());
  z_.apply_transpose_local(b, *domain_, c);
  domain_->comm().allreduce_sum(c);
  const Eigen::VectorXd e = e_solve_->solve(Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(dim)));
  z_.apply(std::span<const double>(e.data(), dim), x);
  return x;
}

void TwoLevel::stored_transpose_product(bool of_c, std::span<const double> r, std::span<double> c) const {
  if (!of_c && (z_.is_sparse() || z_f_.empty())) {
    z_.apply_transpose_local(r, *domain_, c);
  } else if (storage_ == CoarseStorage::float32) {
    std::span<const double> v = r;
    if (!domain_->is_unweighted()) {  // shared pixels counted once over the processes
      domain_->weight_values(r, weighted_);
      v = weighted_;
    }
    (of_c ? correction_f_ : z_f_).transpose_product(v, c);
  } else {
    weighted_transpose_product(correction_, z_.dim(), r, *domain_, c);
  }
}

void TwoLevel::stored_add_product(bool of_c, std::span<const double> e, std::span<double> out) const {
  if (!of_c && (z_.is_sparse() || z_f_.empty())) {
    z_.apply_add(e, out);
  } else if (storage_ == CoarseStorage::float32) {
    (of_c ? correction_f_ : z_f_).add_product(e, out);
  } else {  // C in double, an n × r column-major matrix: a single-pass GEMV
    const auto nd = static_cast<Eigen::Index>(z_.rows()), rd = static_cast<Eigen::Index>(z_.dim());
    Eigen::Map<Eigen::VectorXd>(out.data(), nd) +=
        Eigen::Map<const Eigen::MatrixXd>(correction_.data(), nd, rd) * Eigen::Map<const Eigen::VectorXd>(e.data(), rd);
  }
}

void TwoLevel::apply_impl(std::span<const double> r, std::span<double> out) const {
  const std::size_t dim = z_.dim();
  std::span<double> c(coarse_.data(), dim);
  // Both variants: out = M_BD r + (one of C, Z) E⁻¹ (the other)ᵀ r.
  const bool adef1 = variant_ == DeflationVariant::adef1;
  stored_transpose_product(!adef1, r, c);
  domain_->comm().allreduce_sum(c);
  const Eigen::VectorXd e = e_solve_->solve(Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(dim)));
  base_->apply(r, out);
  stored_add_product(adef1, std::span<const double>(e.data(), dim), out);
}

}  // namespace mm
