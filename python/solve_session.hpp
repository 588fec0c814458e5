#pragma once
// One assembled problem (A, M_BD) and its preconditioner, solved for one
// right-hand side after another: the steps of the runner's solve of a run
// (experiments/run/runner.cpp, solve_run), so that a solve from Python gives the
// CLI's iterates bit for bit. The coarse space is built once and carries over
// from one right-hand side to the next (the Monte-Carlo reuse):
//   a_priori, a_posteriori (Arnoldi from prior_b), a_posteriori_cg with a
//   prior_b: built with the session;
//   a_posteriori_cg without prior_b: the first solve runs with M_BD and keeps
//   its Lanczos vectors, and Z_D comes from them for the solves after it;
//   a_posteriori_restart: each solve harvests its own Z_D (deflated_restart.hpp).
#include <span>
#include <string>
#include <vector>

#include "experiments/run/preconditioner_setup.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/spec/spec.hpp"
#include "solver/pcg.hpp"

namespace mm::py_api {

// One solve: the PCG result and what the preconditioner was.
struct SolveOutcome {
  SolveResult result;
  std::string preconditioner;  // none | bd | two_level (M_BD on a fallback or the first a_posteriori_cg solve)
  std::string coarse_space = "none";
  std::string variant = "-";
  std::size_t dim_z = 0;
  std::vector<double> ritz_values, ritz_residuals;
  std::string fallback;  // why two-level fell back to M_BD; empty otherwise
  // Seconds: the coarse space's set-up and its parts (0 when it was built
  // by an earlier solve), the solve, per iteration; ms per A-product part.
  double coarse_setup_s = 0, prior_s = 0, ritz_s = 0, az_s = 0, factor_s = 0, correction_s = 0;
  double setup_a_products = 0;
  double solve_s = 0, iter_s = 0;
  double depoint_ms = 0, noise_ms = 0, point_ms = 0, reduce_ms = 0, precond_ms = 0;
};

class SolveSession {
 public:
  // spec: the solver section (threads resolved). prior_b: the right-hand side
  // of the noise-only "previous system" for the a posteriori spaces; may be
  // empty for a_posteriori_cg (see above). Collective.
  SolveSession(exp::Problem pb, const exp::SolverSpec& spec, std::vector<double> prior_b);
  SolveSession(const SolveSession&) = delete;  // the preconditioner points into the problem
  SolveSession& operator=(const SolveSession&) = delete;

  // b = Pᵀ N⁻¹ d of this process's TOD (n_samples). Collective.
  std::vector<double> rhs(std::span<const double> tod) const;
  // Solves A x = b (b from rhs, or the problem's own). observer: sees each
  // iteration, may be null; an exception it throws ends the solve. Collective.
  SolveOutcome solve(std::span<const double> b, IterationObserver* observer = nullptr);

  const exp::Problem& problem() const { return pb_; }
  const exp::SolverSpec& spec() const { return spec_; }
  // The coarse space in use for the next solve (0 before a_posteriori_cg's first).
  std::size_t dim_z() const { return pre_.dim_z; }

 private:
  exp::Problem pb_;
  exp::SolverSpec spec_;
  exp::PreconditionerSetup pre_;
  bool coarse_from_first_ = false;  // a_posteriori_cg without prior_b, until its first solve
  bool restart_ = false;
  bool setup_reported_ = false;  // the set-up's cost goes to the first solve's outcome only
};

}  // namespace mm::py_api
