#include "solver/pcg.hpp"

#include <cmath>
#include <stdexcept>

namespace mm {

std::string to_string(StopReason r) {
  switch (r) {
    case StopReason::converged: return "converged";
    case StopReason::max_iterations: return "max_iterations";
    case StopReason::breakdown: return "breakdown";
  }
  return "unknown";
}

SolveResult pcg(const LinearOperator& a, const Preconditioner& m, std::span<const double> b, const PixelDomain& domain,
                const StoppingCriterion& stop, IterationObserver* observer, const PcgOptions& options) {
  const std::size_t n = b.size();
  if (a.rows() != n || m.rows() != n || domain.size() != n)
    throw std::invalid_argument("pcg: operator, preconditioner, domain and right-hand side sizes differ");
  SolveResult res;
  res.x.assign(n, 0.0);
  std::vector<double> r(b.begin(), b.end()), z(n), p(n), q(n);

  m.apply(r, z);
  auto [rho, rr] = domain.dot2(r, z, r, r);
  const double bb = rr;
  res.rel_residual.push_back(1.0);
  if (bb == 0.0) {
    res.reason = StopReason::converged;
    return res;
  }
  auto keep = [&](int i) {
    if (!options.keep_lanczos_vectors) return;
    const double scale = (i % 2 ? -1.0 : 1.0) / std::sqrt(rho);
    std::vector<double> v(z);
    for (double& x : v) x *= scale;
    res.lanczos_vectors.push_back(std::move(v));
  };
  keep(0);
  p = z;
  for (int it = 1; it <= stop.max_iterations; ++it) {
    a.apply(p, q);
    const double pq = domain.dot(p, q);
    if (!(pq > 0.0)) {  // A (or M) not positive definite along p, or NaN
      res.reason = StopReason::breakdown;
      break;
    }
    const double alpha = rho / pq;
    for (std::size_t i = 0; i < n; ++i) {
      res.x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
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
    if (it < stop.max_iterations) keep(it);
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  // The recursive residual drifts from the true one in finite precision: report both.
  a.apply(res.x, q);
  for (std::size_t i = 0; i < n; ++i) q[i] = b[i] - q[i];
  res.true_rel_residual = std::sqrt(domain.dot(q, q) / bb);
  return res;
}

}  // namespace mm
