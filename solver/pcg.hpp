#pragma once
// Preconditioned conjugate gradient, from x₀ = 0 or a given starting guess
// (PcgOptions::x0, e.g. the deflated start of a two-level solve, two_level.hpp),
// optionally holding a residual invariant (PcgOptions::invariant, e.g. A-DEF2's
// Zᵀ r = 0, deflation_guard.hpp) to round-off through the whole solve.
//
// per iteration: 1 A-product, 1 M application, 2 pixel-space reductions
// (pᵀAp, then ‖r‖² and rᵀz fused), 3 axpy-like updates; with an invariant,
// one more reduction for its drift, and one A-product on each restoration.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solver/linear_operator.hpp"
#include "solver/pixel_domain.hpp"
#include "solver/preconditioner.hpp"

namespace mm {

// Stop when ‖b − A xᵢ‖₂ / ‖b‖₂ < tolerance (the recursively updated residual;
// the true residual is recomputed once at the end), or after max_iterations,
// or on stagnation: at iteration i ≥ W = stagnation_window, when the best
// residual so far, minⱼ≤ᵢ ‖rⱼ‖/‖b‖, is above kStagnationFactor times the best
// at iteration i − W (it fell by less than 1 % over the last W iterations).
// The best, not the current, residual: CG's residual is not monotone.
struct StoppingCriterion {
  double tolerance = 1e-6;
  int max_iterations = 1000;
  int stagnation_window = 0;  // iterations; 0: never stop on stagnation
};
inline constexpr double kStagnationFactor = 0.99;

// breakdown: a curvature that should be positive was not, pᵀAp ≤ 0 (A not
// positive definite along p, e.g. a band-limited N⁻¹ that is not) or rᵀM r ≤ 0
// (M not positive definite), or either was not finite. The names are written
// to runs.tsv: keep them stable.
enum class StopReason { converged, max_iterations, breakdown, stagnation };
std::string to_string(StopReason r);

struct SolveResult {
  std::vector<double> x;            // (n) the solution
  int iterations = 0;
  StopReason reason = StopReason::max_iterations;
  bool converged() const { return reason == StopReason::converged; }
  std::vector<double> rel_residual;  // (iterations + 1) ‖rᵢ‖/‖b‖; entry 0 is 1 from x₀ = 0, ‖b − A x₀‖/‖b‖ otherwise
  double true_rel_residual = 0;      // ‖b − A x‖/‖b‖ recomputed at the end
  // Why a solve stopped short, with the numbers ("pᵀAp = -3e-05 ≤ 0 at
  // iteration 12 ..."), or why a converged one is odd (b = 0); empty
  // otherwise. For logs, not for parsing.
  std::string detail;
  // PCG's Lanczos coefficients: αᵢ, βᵢ of each iteration (the tridiagonal of
  // M A's Lanczos process follows from them).
  std::vector<double> alpha, beta;
  // With PcgOptions::keep_lanczos_vectors: v_i = (−1)^i z_i / sqrt(r_iᵀ z_i)
  // (z_i = M r_i), one per iteration; with alpha and beta they give the Lanczos
  // relation of M A (ritz.hpp).
  std::vector<std::vector<double>> lanczos_vectors;
  // With PcgOptions::keep_lanczos_products: A v_i for the same v_i, from PCG's
  // own products (A z_i = A p_i − β_i A p_{i−1}), so that A Z_D = (A V) Y
  // costs no A-product. One per iteration done (v_0 … v_{iterations−1}).
  std::vector<std::vector<double>> lanczos_products;
  // With PcgOptions::keep_directions: p_i and A p_i, one each per iteration.
  std::vector<std::vector<double>> directions, direction_products;
  // With PcgOptions::invariant: its drift (ResidualInvariant::drift) for the
  // residual each iteration hands to M, after any restoration (iterations + 1
  // entries, like rel_residual), and how many restorations there were.
  std::vector<double> invariant_drift;
  int restorations = 0;
};

// A linear constraint that the residual keeps in exact arithmetic and that
// the preconditioner relies on, such as A-DEF2's Zᵀ r = 0 from the deflated
// start. In floating point it drifts; PCG measures the drift every iteration
// and restores the constraint when the drift passes threshold(). The
// restoration moves the iterate and the residual together (r = b − A x still
// holds) and takes the constraint's part out of the last search direction
// too (which would otherwise put it back into the next residual); both
// corrections are, to first order, orthogonal to the Krylov vectors built so
// far, so CG goes on without a restart.
class ResidualInvariant {
 public:
  virtual ~ResidualInvariant() = default;
  // How far r is from the constraint, relative (collective: every process
  // gets the same value).
  virtual double drift(std::span<const double> r) const = 0;
  virtual double threshold() const = 0;
  // The last search direction p and its product A p.
  struct Direction {
    std::span<double> p;
    std::span<const double> ap;
  };
  // x += δ and r −= A δ, δ chosen so that the constraint holds again for the
  // r of the last drift() call; the last direction (null at the start, the
  // same on every process) loses its part that would move r off the
  // constraint (collective). Returns drift() of the r it leaves.
  virtual double restore(std::span<double> x, std::span<double> r, const Direction* last) const = 0;
};

// Sees PCG's Lanczos vectors as they are made, for a caller that reduces
// them on the fly (ritz.hpp's regenerated route, which holds dim Z vectors
// instead of one per iteration). v_i comes after the i-th residual, A v_i
// one iteration later, from PCG's own products, as for keep_lanczos_products.
class LanczosSink {
 public:
  virtual ~LanczosSink() = default;
  virtual bool wants_products() const = 0;
  virtual void on_vector(int i, std::span<const double> v) = 0;
  virtual void on_product(int i, std::span<const double> av) = 0;
};

struct PcgOptions {
  bool keep_lanczos_vectors = false;  // costs one pixel vector per iteration
  bool keep_lanczos_products = false; // with keep_lanczos_vectors: one more pixel vector per iteration
  // Every search direction p_i with its product A p_i as PCG formed it
  // (two pixel vectors per iteration): a basis whose products hold exactly,
  // whatever the preconditioner or an invariant's restorations did to the
  // Lanczos recurrence (a Monte-Carlo series' refinement of Z, ritz.hpp).
  bool keep_directions = false;
  // Starting guess (n values), or none for x₀ = 0. A guess costs one
  // A-product for r₀ = b − A x₀; the residuals stay relative to ‖b‖. An
  // optional, not an empty span: a process holding no pixels passes an empty
  // guess and must still take part in that product.
  std::optional<std::span<const double>> x0;
  // A constraint on the residual to hold (see ResidualInvariant); not owned.
  const ResidualInvariant* invariant = nullptr;
  // Handed every Lanczos vector (and, if it wants them, their products); not owned.
  LanczosSink* lanczos_sink = nullptr;
};

// Sees every iteration (progress displays, history writers); solvers never print.
class IterationObserver {
 public:
  virtual ~IterationObserver() = default;
  virtual void on_iteration(int iteration, double rel_residual) = 0;
};

SolveResult pcg(const LinearOperator& a, const Preconditioner& m, std::span<const double> b, const PixelDomain& domain,
                const StoppingCriterion& stop, IterationObserver* observer = nullptr, const PcgOptions& options = {});

}  // namespace mm
