#include "solver/deflated_restart.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "solver/clock.hpp"

namespace mm {

namespace {

// Renumbers a phase's iterations after the ones already done.
class OffsetObserver final : public IterationObserver {
 public:
  OffsetObserver(IterationObserver* inner, int offset) : inner_(inner), offset_(offset) {}
  void on_iteration(int iteration, double rel_residual) override {
    if (inner_) inner_->on_iteration(offset_ + iteration, rel_residual);
  }

 private:
  IterationObserver* inner_;
  int offset_;
};

// The whole solve from its two phases: rest's iterations after first's, and one
// residual history end to end (rest's entry 0, its r₀, adds no iteration).
SolveResult joined(SolveResult first, SolveResult rest) {
  if (!rest.invariant_drift.empty()) {  // none in the M_BD phase: NaN there
    std::vector<double> drift(first.rel_residual.size(), std::nan(""));
    drift.insert(drift.end(), rest.invariant_drift.begin() + 1, rest.invariant_drift.end());
    rest.invariant_drift = std::move(drift);
  }
  first.rel_residual.insert(first.rel_residual.end(), rest.rel_residual.begin() + 1, rest.rel_residual.end());
  rest.rel_residual = std::move(first.rel_residual);
  rest.iterations += first.iterations;
  return rest;
}

}  // namespace

RestartResult deflated_restart_pcg(const SystemMatrix& a, const BlockDiagonal& bd, std::span<const double> b,
                                   const StoppingCriterion& stop, const RestartOptions& options,
                                   IterationObserver* observer) {
  const PixelDomain& domain = a.domain();
  RestartResult out;
  PcgOptions keep;
  keep.keep_lanczos_vectors = true;
  keep.keep_lanczos_products = true;
  const int m = std::max(1, std::min(options.harvest_iterations, stop.max_iterations));
  SolveResult first = pcg(a, bd, b, domain, {stop.tolerance, m, stop.stagnation_window}, observer, keep);
  out.harvest_iterations = first.iterations;
  if (first.reason != StopReason::max_iterations || first.iterations >= stop.max_iterations) {
    first.lanczos_vectors.clear();
    first.lanczos_products.clear();
    out.solve = std::move(first);
    return out;
  }

  const double t1 = now_s();
  // Every Ritz pair below eps_tol, resolved or not (not kResolvedRitzResidual):
  // the restart loses the M_BD solve's search directions, and the unresolved
  // low end of the spectrum is part of what they held (only the resolved
  // pairs cost 12 % more iterations on DeflatedRestart's test).
  RitzSpace rs = lanczos_ritz(first, domain, options.select);
  std::vector<std::vector<double>>().swap(first.lanczos_vectors);  // the basis is no longer needed
  std::vector<std::vector<double>>().swap(first.lanczos_products);
  out.ritz_s = now_s() - t1;
  const int left = stop.max_iterations - first.iterations;
  if (rs.z.dim() == 0) {
    // Nothing to deflate: go on with M_BD from where it stands.
    out.fallback = "no Ritz value below eps_tol after " + std::to_string(first.iterations) +
                   " iterations: went on with M_BD";
    PcgOptions from;
    from.x0 = first.x;
    OffsetObserver shifted(observer, first.iterations);
    SolveResult rest = pcg(a, bd, b, domain, {stop.tolerance, left, stop.stagnation_window}, &shifted, from);
    out.solve = joined(std::move(first), std::move(rest));
    return out;
  }
  out.dim_z = rs.z.dim();
  out.ritz_values = rs.values;
  out.ritz_residuals = rs.residuals;
  const auto tl = TwoLevel::build_with_products(bd, std::move(rs.z), std::move(rs.az), a, options.variant,
                                                options.storage);  // rs.has_az: PCG kept its products
  out.factor_s = tl->setup().factor_s;
  out.correction_s = tl->setup().correction_s;
  out.storage = to_string(tl->storage());
  out.storage_reason = tl->setup().storage_reason;
  out.coarse_gain = tl->setup().coarse_gain;

  // x₀ = x_m + Z E⁻¹ Zᵀ (b − A x_m): Zᵀ r₀ = 0, the deflated start from x_m.
  std::vector<double> r(b.size());
  a.apply(first.x, r);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = b[i] - r[i];
  std::vector<double> x0 = tl->deflated_start(r);
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] += first.x[i];
  PcgOptions from;
  from.x0 = x0;
  std::optional<DeflationGuard> guard;
  if (options.variant == DeflationVariant::adef2) from.invariant = &guard.emplace(*tl, a);
  OffsetObserver shifted(observer, first.iterations);
  out.restarted = true;
  SolveResult rest = pcg(a, *tl, b, domain, {stop.tolerance, left, stop.stagnation_window}, &shifted, from);
  out.solve = joined(std::move(first), std::move(rest));
  return out;
}

}  // namespace mm
