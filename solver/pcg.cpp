#include "solver/pcg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mm {

namespace {
// v as %.3e, for the stop details.
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}
// Measures the invariant's drift for r (nothing without one), restores it when
// the drift passes the threshold, and records the drift r is left with.
// last: the last search direction and its product (null at the start).
void hold_invariant(const PcgOptions& options, std::span<double> x, std::span<double> r,
                    const ResidualInvariant::Direction* last, SolveResult& res) {
  const ResidualInvariant* inv = options.invariant;
  if (!inv) return;
  double d = inv->drift(r);
  if (d > inv->threshold()) {
    d = inv->restore(x, r, last);
    ++res.restorations;
  }
  res.invariant_drift.push_back(d);
}

}  // namespace

std::string to_string(StopReason r) {
  switch (r) {
    case StopReason::converged: return "converged";
    case StopReason::max_iterations: return "max_iterations";
    case StopReason::breakdown: return "breakdown";
    case StopReason::stagnation: return "stagnation";
  }
  return "unknown";
}

SolveResult pcg(const LinearOperator& a, const Preconditioner& m, std::span<const double> b, const PixelDomain& domain,
                const StoppingCriterion& stop, IterationObserver* observer, const PcgOptions& options) {
  const std::size_t n = b.size();
  if (a.rows() != n || m.rows() != n || domain.size() != n)
    throw std::invalid_argument("pcg: operator, preconditioner, domain and right-hand side sizes differ");
  if (options.x0 && options.x0->size() != n)
    throw std::invalid_argument("pcg: a starting guess of " + std::to_string(options.x0->size()) + " values for " +
                                std::to_string(n) + " unknowns");
  SolveResult res;
  res.x.assign(n, 0.0);
  std::vector<double> r(b.begin(), b.end()), z(n), p(n), q(n);
  const double bb = domain.dot(r, r);
  if (bb == 0.0) {  // x = 0 solves it exactly, whatever the start
    res.rel_residual.push_back(0.0);
    res.reason = StopReason::converged;
    res.detail = "b = 0: x = 0 solves it (a time stream of zeros?)";
    return res;
  }
  if (!std::isfinite(bb)) {  // before M sees it: a NaN would read as an indefinite preconditioner
    res.rel_residual.push_back(std::nan(""));
    res.true_rel_residual = std::nan("");
    res.reason = StopReason::breakdown;
    res.detail = "the right-hand side b has a non-finite value (NaN or infinity): the data or N⁻¹ hold one";
    return res;
  }
  if (options.x0) {
    res.x.assign(options.x0->begin(), options.x0->end());
    a.apply(res.x, q);
    for (std::size_t i = 0; i < n; ++i) r[i] -= q[i];
  }
  hold_invariant(options, res.x, r, nullptr, res);
  m.apply(r, z);
  auto [rho, rr] = domain.dot2(r, z, r, r);
  res.rel_residual.push_back(std::sqrt(rr / bb));
  if (res.rel_residual.back() < stop.tolerance) {  // the start already solves it
    res.reason = StopReason::converged;
    res.true_rel_residual = res.rel_residual.back();
    return res;
  }
  LanczosSink* sink = options.lanczos_sink;
  auto keep = [&](int i) {
    if (!options.keep_lanczos_vectors && !sink) return;
    const double scale = (i % 2 ? -1.0 : 1.0) / std::sqrt(rho);
    std::vector<double> v(z);
    for (double& x : v) x *= scale;
    if (sink) sink->on_vector(i, v);
    if (options.keep_lanczos_vectors) res.lanczos_vectors.push_back(std::move(v));
  };
  if (!(rho > 0.0)) {  // bᵀM b: M not positive definite, or NaN
    res.reason = StopReason::breakdown;
    res.detail = std::string("r₀ᵀM r₀ = ") + sci(rho) + " is not > 0: the preconditioner is not positive definite";
    res.true_rel_residual = res.rel_residual.back();  // x = x₀
    return res;
  }
  keep(0);
  p = z;
  std::vector<double> best{1.0};  // (iterations + 1) minⱼ≤ᵢ ‖rⱼ‖/‖b‖, for the stagnation rule
  // keep_lanczos_products: q_prev holds A p of the previous iteration.
  const bool kept_products = options.keep_lanczos_vectors && options.keep_lanczos_products;
  const bool products = kept_products || (sink && sink->wants_products());
  std::vector<double> q_prev(products ? n : 0);
  for (int it = 1; it <= stop.max_iterations; ++it) {
    a.apply(p, q);
    if (options.keep_directions) {
      res.directions.push_back(p);
      res.direction_products.push_back(q);
    }
    if (products) {
      // v_{it−1} = ±z_{it−1}/√ρ_{it−1} and z_{it−1} = p_{it−1} − β_{it−1} p_{it−2},
      // so A v_{it−1} = ±(q − β_{it−1} q_prev)/√ρ_{it−1} (ρ is still ρ_{it−1} here).
      const int i = it - 1;
      const double scale = (i % 2 ? -1.0 : 1.0) / std::sqrt(rho);
      const double beta = i > 0 ? res.beta[static_cast<std::size_t>(i - 1)] : 0.0;
      std::vector<double> av(n);
      for (std::size_t k = 0; k < n; ++k) av[k] = scale * (q[k] - beta * q_prev[k]);
      if (sink) sink->on_product(i, av);
      if (kept_products) res.lanczos_products.push_back(std::move(av));
      q_prev = q;
    }
    const double pq = domain.dot(p, q);
    if (!(pq > 0.0)) {  // A not positive definite along p, or NaN
      res.reason = StopReason::breakdown;
      res.detail = std::string("pᵀAp = ") + sci(pq) + " is not > 0 at iteration " + std::to_string(it) +
                   ": A is not positive definite (e.g. a band-limited N⁻¹ that is not)";
      break;
    }
    const double alpha = rho / pq;
    for (std::size_t i = 0; i < n; ++i) {
      res.x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    const ResidualInvariant::Direction last{p, q};
    hold_invariant(options, res.x, r, &last, res);
    m.apply(r, z);
    const auto [rho_new, rr_new] = domain.dot2(r, z, r, r);
    const double rel = std::sqrt(rr_new / bb);
    res.iterations = it;
    res.rel_residual.push_back(rel);
    res.alpha.push_back(alpha);
    if (observer) observer->on_iteration(it, rel);
    const double beta = rho_new / rho;
    res.beta.push_back(beta);  // also on the last iteration: the Lanczos residual needs it
    rho = rho_new;
    if (rel < stop.tolerance) {
      res.reason = StopReason::converged;
      break;
    }
    if (!(rho > 0.0)) {  // the next step would divide by rᵀz: M not positive definite, or NaN
      res.reason = StopReason::breakdown;
      res.detail = std::string("rᵀM r = ") + sci(rho) + " is not > 0 at iteration " + std::to_string(it) +
                   ": the preconditioner is not positive definite";
      break;
    }
    best.push_back(std::min(best.back(), rel));
    const int w = stop.stagnation_window;
    if (w > 0 && it >= w && best[static_cast<std::size_t>(it)] > kStagnationFactor * best[static_cast<std::size_t>(it - w)]) {
      res.reason = StopReason::stagnation;
      res.detail = std::string("the best residual ") + sci(best.back()) + " fell by less than 1 % over the last " +
                   std::to_string(w) + " iterations (solver.stagnation_window)";
      break;
    }
    if (it < stop.max_iterations) keep(it);
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  if (res.reason == StopReason::max_iterations)
    res.detail = std::string("residual ") + sci(res.rel_residual.back()) + " after max_iterations = " +
                 std::to_string(stop.max_iterations);
  // The recursive residual drifts from the true one in finite precision: report both.
  a.apply(res.x, q);
  for (std::size_t i = 0; i < n; ++i) q[i] = b[i] - q[i];
  res.true_rel_residual = std::sqrt(domain.dot(q, q) / bb);
  return res;
}

}  // namespace mm
