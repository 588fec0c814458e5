#pragma once
// Builds the preconditioner a run asks for (solver.preconditioner and
// solver.coarse_space) on an assembled Problem, and says what it cost.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "experiments/run/problem.hpp"
#include "experiments/spec/spec.hpp"
#include "solver/deflated_restart.hpp"
#include "solver/deflation_guard.hpp"
#include "solver/pcg.hpp"
#include "solver/preconditioner.hpp"
#include "solver/two_level.hpp"

namespace mm::exp {

struct PreconditionerSetup {
  std::unique_ptr<Preconditioner> owned;  // the two-level one; M_BD lives in the Problem
  const Preconditioner* m = nullptr;      // what PCG uses
  const TwoLevel* two_level = nullptr;    // m when it is two-level, for the deflated start
  // A-DEF2 from the deflated start: what holds Zᵀ r = 0 through the solve
  // (PcgOptions::invariant); null otherwise.
  std::unique_ptr<DeflationGuard> guard;
  std::string coarse_space = "none";
  // Which columns: hit_fractions or binned (a priori, see a_priori_space), ritz (a posteriori), "-".
  std::string coarse_columns = "-";
  std::size_t dim_z = 0;
  std::vector<double> ritz_values, ritz_residuals;  // a posteriori: the kept Ritz pairs
  double setup_s = 0;       // coarse-space set-up: prior solve, A Z, E
  double a_products = 0;    // the same in units of one A·x
  int prior_iterations = 0; // iterations of the prior solve (a posteriori)
  // The split of setup_s (runs.tsv): the prior solve (Arnoldi or PCG; 0 when
  // its Lanczos coefficients came from an earlier solve), the Ritz vectors
  // from its basis, then TwoLevel's A Z, E and its factorisation, C.
  double prior_s = 0, ritz_s = 0, az_s = 0, factor_s = 0, correction_s = 0;
  // How C and a dense Z are held, and why (runs.tsv); the coarse gain γ.
  std::string storage = "-", storage_reason = "-";
  double coarse_gain = 0;
  // Non-empty when the run asked for two-level and fell back to M_BD (an a
  // posteriori space with no Ritz value below eps_tol): why, for runs.tsv.
  std::string fallback;
};

// prior_b: the right-hand side of the "previous system" (same A) that the a
// posteriori coarse spaces are extracted from; unused otherwise.
// lanczos: for a_posteriori_cg, an earlier PCG result with Lanczos vectors to
// use instead of a prior solve (the Monte-Carlo case); may be null.
PreconditionerSetup setup_preconditioner(const Problem& pb, const SolverSpec& spec, std::span<const double> prior_b,
                                         const SolveResult* lanczos = nullptr);

// Where the prior PCG solve of a_posteriori_cg stops: solver.prior_tolerance,
// or a third of solver.tolerance when it is 0. Why deeper than the solves it
// serves: its last iterations are those that resolve the smallest
// eigenvalues, and where a solve to the tolerance stops is itself a round-off
// matter (a battery problem of issue 28 took 470 or 490 iterations with 1 or
// 2 threads, and the space built from it 187 or 168 iterations); to a third
// of the tolerance, 167-168 in every path. A tenth held the counts as well
// but took more unresolved pairs into Z on an easy problem, 33 iterations
// against M_BD's 29 (docs/two_level.md, "In finite precision").
double prior_pcg_tolerance(const SolverSpec& spec);

// The a priori coarse space solver.a_priori_columns asks for: the paper's
// Z_S (hit fractions), or each interval group's binned offset M_BD Pᵀ D 1_g
// (CoarseSpace::a_priori_binned), which `auto` takes where Z_S's columns are
// dependent. columns: set to which. Collective.
CoarseSpace a_priori_space(const Problem& pb, const SolverSpec& spec, std::string& columns);

// What a restarted solve (a_posteriori_restart) reports as its coarse set-up:
// the Ritz vectors, E and C (no prior solve, no A-product for A Z; the
// harvest is in the solve). It holds no preconditioner (m is null): the
// two-level one lived inside the solve, and every restarted solve starts
// from M_BD.
PreconditionerSetup restart_setup(const RestartResult& rr);

}  // namespace mm::exp
