#pragma once
// A two-level solve of a single right-hand side with no prior solve (which
// the paper counts in full): the coarse space is harvested from the M_BD
// solve's own first iterations.
//
//   1. PCG with M_BD for `harvest_iterations` iterations, keeping its Lanczos
//      vectors v_i and their products A v_i (PCG's own: no extra A-product).
//   2. Ritz pairs of M_BD A from PCG's tridiagonal (ritz.hpp, lanczos_ritz):
//      Z_D = V Y, and A Z_D = (A V) Y, again without an A-product.
//   3. TwoLevel from Z_D and A Z_D (E, C; A-DEF2 by default), then PCG again
//      from the current iterate corrected onto range(Z), x₀ = x_m + Z E⁻¹ Zᵀ r_m
//      (the deflated start, two_level.hpp), to the same tolerance on ‖b‖;
//      A-DEF2 holds Zᵀ r = 0 through it (deflation_guard.hpp).
//
// Extra cost over M_BD: two pixel vectors per harvested iteration held until
// the restart, two GEMMs of n × m × dim Z, E (n dim Z² flops), C (dim Z
// M_BD applications), 2 A-products at the restart (r_m and PCG's r₀), and a
// dearer M per iteration after it. What it cannot gain: in exact arithmetic
// every iterate stays in M_BD's Krylov space, where M_BD's CG is optimal, so
// it can only win back iterations that finite precision costs M_BD; measured
// on case 1 and on case 3 at the paper's size it does not (docs/two_level.md,
// "A single right-hand side").
#include <span>
#include <string>
#include <vector>

#include "solver/block_diagonal.hpp"
#include "solver/deflation_guard.hpp"
#include "solver/pcg.hpp"
#include "solver/ritz.hpp"
#include "solver/system_matrix.hpp"
#include "solver/two_level.hpp"

namespace mm {

struct RestartOptions {
  int harvest_iterations = 100;  // m: M_BD iterations before the restart
  RitzSelection select;          // which Ritz pairs enter Z_D (eps_tol, max_dim)
  DeflationVariant variant = DeflationVariant::adef2;
  CoarseStorage storage = CoarseStorage::automatic;
};

struct RestartResult {
  // The whole solve: x, iterations (harvest + after the restart), the residual
  // history of both phases end to end (iterations + 1 entries), the stop.
  SolveResult solve;
  int harvest_iterations = 0;     // done with M_BD (the whole solve when it stopped first)
  bool restarted = false;         // whether the two-level phase ran
  std::size_t dim_z = 0;
  std::vector<double> ritz_values, ritz_residuals;
  double ritz_s = 0;              // Z_D and A Z_D from the basis
  double factor_s = 0, correction_s = 0;  // E and its factorisation, C
  std::string storage = "-", storage_reason = "-";  // how C and Z_D were held, and why
  double coarse_gain = 0;                 // γ (coarse_gain.hpp)
  std::string fallback;           // why no restart happened although M_BD had not converged; empty otherwise
};

// observer: sees every iteration, numbered through both phases. Collective.
RestartResult deflated_restart_pcg(const SystemMatrix& a, const BlockDiagonal& bd, std::span<const double> b,
                                   const StoppingCriterion& stop, const RestartOptions& options,
                                   IterationObserver* observer = nullptr);

}  // namespace mm
