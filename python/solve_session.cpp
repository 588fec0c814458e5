#include "python/solve_session.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "experiments/run/timed_preconditioner.hpp"
#include "solver/clock.hpp"
#include "solver/deflated_restart.hpp"

namespace mm::py_api {

SolveSession::SolveSession(exp::Problem pb, const exp::SolverSpec& spec, std::vector<double> prior_b)
    : pb_(std::move(pb)), spec_(spec) {
  const bool posterior = spec_.a_posteriori();
  restart_ = spec_.harvests();
  coarse_from_first_ = spec_.coarse_space == "a_posteriori_cg" && prior_b.empty();
  if (posterior && prior_b.empty() && !coarse_from_first_)
    throw std::invalid_argument("coarse_space = \"" + spec_.coarse_space +
                                "\" needs prior_tod: a noise-only TOD of the same samples, the previous system "
                                "its coarse space is extracted from");
  if (!coarse_from_first_) pre_ = exp::setup_preconditioner(pb_, spec_, prior_b);
}

std::vector<double> SolveSession::rhs(std::span<const double> tod) const {
  std::vector<double> b(pb_.domain->size(), 0.0);
  pb_.a->rhs(tod, b);
  return b;
}

SolveOutcome SolveSession::solve(std::span<const double> b, IterationObserver* observer) {
  if (b.size() != pb_.domain->size()) throw std::invalid_argument("solve: b has the wrong length");
  const bool bd_first = coarse_from_first_;
  const StoppingCriterion stop{spec_.tolerance, spec_.max_iterations, spec_.stagnation_window};
  SolveOutcome out;
  std::vector<double> x0;  // the deflated start: Zᵀ r₀ = 0 (docs/two_level.md)
  const PcgOptions popt = exp::solve_options(spec_, pre_, bd_first, b, x0);
  const Preconditioner& m = bd_first || restart_ ? static_cast<const Preconditioner&>(*pb_.bd) : *pre_.m;
  const exp::TimedPreconditioner timed(m);
  const auto t_solve = std::chrono::steady_clock::now();
  pb_.a->set_timing(true);
  struct TimingOff {  // also when the observer ends the solve with an exception
    const SystemMatrix& a;
    ~TimingOff() { a.set_timing(false); }
  } timing_off{*pb_.a};
  const ProductTimings before = pb_.a->timings();
  exp::PreconditionerSetup restart_pre;  // what a restarted solve harvested
  if (restart_) {
    RestartResult rr = deflated_restart_pcg(*pb_.a, *pb_.bd, b, stop, exp::restart_options(spec_), observer);
    out.result = std::move(rr.solve);
    restart_pre = exp::restart_setup(rr);
  } else {
    out.result = pcg(*pb_.a, timed, b, *pb_.domain, stop, observer, popt);
  }
  out.solve_s = seconds_since(t_solve);
  pb_.a->set_timing(false);
  const ProductTimings& after = pb_.a->timings();
  const double products = static_cast<double>(std::max<std::size_t>(1, after.products - before.products));
  out.depoint_ms = 1e3 * (after.depoint_s - before.depoint_s) / products;
  out.noise_ms = 1e3 * (after.fft_s - before.fft_s) / products;
  out.point_ms = 1e3 * (after.point_s - before.point_s) / products;
  out.reduce_ms = 1e3 * (after.reduce_s - before.reduce_s) / products;
  out.precond_ms = restart_ ? 0.0 : 1e3 * timed.seconds() / std::max(1, timed.applications());
  out.iter_s = out.result.iterations > 0 ? out.solve_s / (out.result.iterations + 1) : 0.0;

  // What the solve used, and what the set-up cost (reported once).
  const exp::PreconditionerSetup& used = restart_ ? restart_pre : pre_;
  const bool two_level = !bd_first && used.dim_z > 0;
  out.preconditioner = two_level ? std::string("two_level") : m.name();
  out.coarse_space = two_level ? spec_.coarse_space : "none";
  out.variant = two_level ? spec_.variant : "-";
  out.dim_z = two_level ? used.dim_z : 0;
  if (two_level) {
    out.ritz_values = used.ritz_values;
    out.ritz_residuals = used.ritz_residuals;
  }
  out.fallback = used.fallback;
  if (restart_ || !setup_reported_) {
    out.coarse_setup_s = used.setup_s;
    out.prior_s = used.prior_s;
    out.ritz_s = used.ritz_s;
    out.az_s = used.az_s;
    out.factor_s = used.factor_s;
    out.correction_s = used.correction_s;
    out.setup_a_products = used.a_products;
  }
  if (!bd_first) setup_reported_ = true;
  if (bd_first) {  // Z_D from this solve's Lanczos vectors, for the next right-hand sides
    pre_ = exp::setup_preconditioner(pb_, spec_, b, &out.result);
    coarse_from_first_ = false;
    out.result.lanczos_vectors.clear();
    out.result.lanczos_products.clear();
  }
  return out;
}

}  // namespace mm::py_api
