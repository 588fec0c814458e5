#pragma once
// A posteriori coarse spaces Z_D from approximate eigenvectors of M A with
// small eigenvalues (paper section 3.3.2; docs/two_level.md).
//
//   arnoldi_ritz: Arnoldi on M A (the Krylov basis W_m and Hessenberg H_m of a
//     left-preconditioned GMRES solve of A x = b); Ritz pairs (λ, y) of H_m with
//     Re λ < eps_tol give Z_D = W_m Y. Cost: m A-products, m M applications.
//   lanczos_ritz: the same from a PCG solve already made, with no extra
//     A-product: PCG's α, β give the Lanczos tridiagonal T_m of M A and its
//     Lanczos vectors v_i = ±z_i/√(r_iᵀz_i) the basis (Saad, Iterative Methods,
//     section 6.7.3).
//   lanczos_rayleigh_ritz: from the same PCG solve, with its products A v_i:
//     the Rayleigh–Ritz pairs of the pencil (A, M⁻¹) on span{v_i} itself,
//     from the Gram matrices Vᵀ A V and Vᵀ M⁻¹ V instead of T_m.
#include <limits>
#include <span>
#include <vector>

#include "solver/block_diagonal.hpp"
#include "solver/coarse_space.hpp"
#include "solver/linear_operator.hpp"
#include "solver/pcg.hpp"
#include "solver/pixel_domain.hpp"
#include "solver/preconditioner.hpp"

namespace mm {

struct RitzSelection {
  double eps_tol = 0.2;     // keep Ritz values with Re λ < eps_tol
  std::size_t max_dim = 0;  // keep at most this many (the smallest first); 0 = no cap
  // ... and whose residual estimate ‖M A u − λ u‖ (unit u) is at most this
  // times λ; infinity keeps every pair below eps_tol.
  double max_relative_residual = std::numeric_limits<double>::infinity();
};

// The a posteriori space from a PCG solve's Lanczos coefficients
// (a_posteriori_cg) keeps only the pairs its Lanczos process has resolved,
// with a residual estimate of at most λ. Without the others its iteration
// counts agree to 2 % whatever the thread count or FFT length; with them
// they did not (168 against 188 iterations, 396 against 422, on two battery
// problems of issue 28; docs/two_level.md, "In finite precision"). 3 λ did
// not hold them; 0.3 λ held them but cost 20 % of the gain on the
// regression problems (134 -> 163 iterations). The Arnoldi space (fully
// orthogonalised) held its counts with every pair, and keeps them.
inline constexpr double kResolvedRitzResidual = 1.0;

// Why lanczos_rayleigh_ritz: T_m is V's projection of M A only while the
// Lanczos vectors stay orthogonal. PCG loses that orthogonality as Ritz pairs
// converge, and T_m's unresolved Ritz vectors then follow the round-off: on
// a battery problem of issue 28 the a posteriori counts were 125 or 138 with
// two FFT block lengths. Rayleigh–Ritz on span(V) through the Gram matrices
// needs no orthogonality (nearly dependent directions of V, the "ghosts", are
// dropped with G's small eigenvalues), and its pairs below eps_tol are all
// kept: in a dense float64 study of that problem with A-products perturbed by
// 0 to 1e-13 (tests/two_level/lanczos_roundoff.py), T_m's resolved pairs gave
// 126 to 131 iterations and these 124 to 126 (docs/two_level.md, "In finite
// precision"). Cost: two Grams of m² n and an
// m × m eigen-decomposition.
inline constexpr double kKrylovDependent = 1e-10;  // G's eigenvalues below this times its largest are dropped

struct RitzSpace {
  CoarseSpace z;                   // Z_D, unit-norm columns
  std::vector<double> values;      // kept Ritz values (real parts), ascending
  std::vector<double> residuals;   // estimate of ‖M A u − λ u‖ for each kept unit u
  std::vector<double> all_values;  // every Ritz value of the Krylov space (real parts), ascending
  std::size_t krylov_dim = 0;      // m
  double a_products = 0;           // spent building it
  double ritz_s = 0;               // of the time spent, forming Z_D from the Krylov basis (arnoldi_ritz)
  // arnoldi_ritz with_products, or lanczos_ritz from a PCG result that kept
  // its Lanczos products: A Z_D (n × dim Z, column-major), so that TwoLevel
  // needs no A-product. Else empty.
  std::vector<double> az;
  bool has_az = false;  // whether az was formed (it is empty on a process holding no pixels)
  // regenerated_lanczos_ritz: the largest relative difference between the two
  // solves' α (0 when the second made the first's vectors bit for bit).
  double regeneration_mismatch = 0;
};

// Arnoldi from w₁ = M b / ‖M b‖, stopping when the GMRES residual estimate
// ‖M (b − A x_m)‖ / ‖M b‖ < tol or after max_steps. with_products: keep
// each step's A w_j too (one more pixel vector per step) and return A Z_D in
// RitzSpace::az, so that the two-level set-up needs no A-product.
RitzSpace arnoldi_ritz(const LinearOperator& a, const Preconditioner& m, std::span<const double> b,
                       const PixelDomain& domain, double tol, int max_steps, const RitzSelection& select,
                       bool with_products = false);

// From a PCG result made with PcgOptions::keep_lanczos_vectors (and, for
// RitzSpace::az, keep_lanczos_products).
RitzSpace lanczos_ritz(const SolveResult& pcg_result, const PixelDomain& domain, const RitzSelection& select);

// lanczos_ritz's Z_D without the Lanczos vectors held, for a prior whose m
// vectors do not fit in memory: `first` is a PCG solve of A x = b with M
// from x₀ = 0 made without keep_lanczos_vectors; its α, β give T_m and the
// resolved pairs' coefficients Y. A second PCG solve of m iterations, the
// same in every operation, regenerates v_0 … v_{m−1} one at a time and
// accumulates Z_D = V Y (ritz_accumulator.hpp), and with with_products
// A Z_D = (A V) Y from its own products. Holds dim Z (2 dim Z) vectors and a
// block of 16 (32), where lanczos_ritz holds m (2m); costs the second solve's
// m + 1 A-products. The suite's products sum in a fixed order for given
// process and thread counts (system_matrix.cpp), so the two solves agree
// bit for bit; RitzSpace::regeneration_mismatch says whether they did.
// Collective.
RitzSpace regenerated_lanczos_ritz(const SolveResult& first, const LinearOperator& a, const Preconditioner& m,
                                   std::span<const double> b, const PixelDomain& domain, const RitzSelection& select,
                                   bool with_products);

// From a PCG result made with keep_lanczos_vectors and keep_lanczos_products,
// preconditioned by `bd`: every Rayleigh–Ritz pair of (A, bd⁻¹) on the
// Lanczos vectors' span with value below select.eps_tol (at most max_dim,
// the smallest first; max_relative_residual is not used: see above), with
// RitzSpace::az. residuals: ‖M A u − θ u‖ of the unit Ritz vectors.
// Collective (two reductions of m² values, one of dim Z).
RitzSpace lanczos_rayleigh_ritz(const SolveResult& pcg_result, const BlockDiagonal& bd, const PixelDomain& domain,
                                const RitzSelection& select);

// The same Rayleigh–Ritz on any basis V with its products A V (one vector
// each, equal lengths): lanczos_rayleigh_ritz's V is a PCG solve's Lanczos
// vectors; a Monte-Carlo series' refinement (solver.refine_solves) takes a
// coarse space Z with its A Z and a later solve's search directions p with
// their A p, so that the Ritz vectors of span{Z, P} improve on Z with no
// A-product. Collective.
RitzSpace rayleigh_ritz(const std::vector<std::vector<double>>& basis, const std::vector<std::vector<double>>& products,
                        const BlockDiagonal& bd, const PixelDomain& domain, const RitzSelection& select);

}  // namespace mm
