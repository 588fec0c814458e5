#pragma once
// The standard preconditioner M_BD = (Pᵀ diag(N⁻¹) P)⁻¹: one n_stokes × n_stokes
// block per pixel, inverted once.
#include <cstddef>
#include <span>
#include <vector>

#include "solver/inverse_noise.hpp"
#include "solver/pointing.hpp"
#include "solver/preconditioner.hpp"

namespace mm {

// The blocks Pᵀ diag(N⁻¹) P before inversion, and a per-pixel conditioning test.
struct PixelBlocks {
  int n_stokes = 1;
  // (n_pixels × 6) upper triangle (II, IQ, IU, QQ, QU, UU) for IQU; (n_pixels) for I.
  std::vector<double> values;
  std::vector<double> hits;  // (n_pixels) samples per pixel

  // Sums w wᵀ · N⁻¹_tt over the samples of each pixel.
  static PixelBlocks accumulate(const Pointing& pointing, const InverseNoise& noise);
  std::size_t n_pixels() const { return hits.size(); }
  // Reciprocal condition number λ_min / λ_max of pixel p's block (1 for I only).
  double rcond(std::size_t p) const;
};

class BlockDiagonal final : public Preconditioner {
 public:
  // Inverts every block; throws if one is singular (exclude such pixels first).
  static BlockDiagonal from(const PixelBlocks& blocks);

  std::size_t rows() const override { return inverse_.size() / (n_stokes_ == 3 ? 6 : 1) * n_stokes_; }
  std::size_t cols() const override { return rows(); }
  std::string name() const override { return "bd"; }
  int n_stokes() const { return n_stokes_; }
  // y = M_BD⁻¹ x on the pixels [first_pixel, first_pixel + x.size() / n_stokes):
  // the blocks Pᵀ diag(N⁻¹) P themselves, each inverted back from the stored
  // inverse (set-up only: the two-level preconditioner's measure of how much
  // its coarse solve amplifies, coarse_gain.hpp).
  void apply_blocks(std::span<const double> x, std::span<double> y, std::size_t first_pixel = 0) const;
  // The inverted blocks, PixelBlocks::values' layout: the white-noise covariance
  // (Pᵀ diag(N⁻¹) P)⁻¹ of each pixel's I, Q, U (the map products, K²).
  std::span<const double> inverse_blocks() const { return inverse_; }

 private:
  void apply_impl(std::span<const double> r, std::span<double> z) const override;

  int n_stokes_ = 1;
  std::vector<double> inverse_;  // same layout as PixelBlocks::values
};

// The pixels to drop before solving: never hit, or rcond below the threshold.
// Returns (n_pixels) flags.
std::vector<char> ill_conditioned_pixels(const PixelBlocks& blocks, double rcond_threshold);

}  // namespace mm
