#pragma once
// How much a two-level preconditioner's coarse solve amplifies: the gain
//
//   γ = max over y ≠ 0 of  yᵀ F y / yᵀ E y,   F = Zᵀ M_BD⁻¹ Z,  E = Zᵀ A Z,
//
// the ratio of M_BD's own scale to A's on range(Z). M_BD⁻¹ = Pᵀ diag(N⁻¹) P
// is A with the noise's correlations left out, so γ is about 1 where the
// white noise dominates, and large for a near-null column: the I monopole
// 1_I, on which 1/f noise leaves A 1_I ≈ 0, has γ ≈ 1.1e5 on issue 28's
// seed-4 grid (tests/two_level/battery.py, grid_intensity_seed4).
// An error ε·‖r‖ in the coarse right-hand side (Zᵀ r, Cᵀ r) comes out of
// Z E⁻¹ as up to γ·ε of M_BD r: γ is what turns float32 rounding and the
// drift of Zᵀ r into a perturbed preconditioner (docs/two_level.md,
// "In finite precision").
#include <Eigen/Dense>

#include "solver/block_diagonal.hpp"
#include "solver/coarse_space.hpp"
#include "solver/pixel_domain.hpp"

namespace mm {

// F = Zᵀ W M_BD⁻¹ Z, W the pixel-domain weights: this process's part (sum
// over processes for the whole). Dense Z in row blocks (no n × r copy), sparse
// Z column by column.
Eigen::MatrixXd block_gram_local(const CoarseSpace& z, const BlockDiagonal& bd, const PixelDomain& domain);

// γ for E and F (r × r, symmetric; E's null directions, as CoarseSolve
// counts them, are left out).
double coarse_gain(const Eigen::MatrixXd& e, const Eigen::MatrixXd& f);

}  // namespace mm
