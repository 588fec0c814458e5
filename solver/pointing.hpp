#pragma once
// The pointing matrix P (n_samples × n_stokes·n_pixels): row t has one non-zero
// (1) for total intensity, three (1, cos 2ψ_t, sin 2ψ_t) for I, Q, U. Pixels are
// compressed to the observed ones; flagged samples and the samples of excluded
// pixels have an all-zero row (index −1).
//
// Memory per sample: 4 B pixel index, plus for IQU either 16 B (cos 2ψ, sin 2ψ)
// or, when the samples take at most 256 distinct (cos 2ψ, sin 2ψ) pairs, 1 B:
// the pair's index in a table. Every simulated polariser schedule steps by 45°
// and takes 4 pairs. The table holds the very doubles it was given, so the two
// storages give bit-identical products; the table streams 5 B per sample
// instead of 20. Tabled, P also indexes its runs of one pixel (PixelRuns, 8 B
// a run, about 1 B a sample at case 1), which its kernels then walk instead of
// the samples (pointing_kernels.hpp): bit for bit the same products again.
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "solver/linear_operator.hpp"
#include "solver/pixel_runs.hpp"

namespace mm {

// The sky pixel of a flagged sample: it gets an all-zero row of P, as the
// samples of excluded pixels do, and SystemMatrix::rhs leaves its datum out
// of b, so that it takes no part in the solution.
inline constexpr int64_t kFlaggedPixel = -1;

// How the Q, U weights are held. automatic: as a table where the data allow
// it (at most kMaxWeightPairs distinct pairs), else dense. dense: always dense
// (the benchmark's and the tests' reference).
enum class WeightStorage { automatic, dense };

class Pointing final : public LinearOperator {
 public:
  static constexpr std::size_t kMaxWeightPairs = 256;

  // sky_pixel: (n_samples) HEALPix index of each sample, in [0, n_sky_pixels),
  // or kFlaggedPixel.
  // psi_rad:   (n_samples) polariser angle, read only when n_stokes == 3.
  // Where the angles give few pairs the table is made from them directly,
  // without the dense weights ever being held (5 B a sample at the peak, not 21).
  static Pointing build(std::span<const int64_t> sky_pixel, std::span<const double> psi_rad, int n_stokes,
                        int64_t n_sky_pixels, WeightStorage storage = WeightStorage::automatic);
  // The same from the Q and U weights themselves (imported data):
  // qu_weights: (n_samples × 2) cos 2ψ, sin 2ψ interleaved, read only when n_stokes == 3.
  static Pointing from_weights(std::span<const int64_t> sky_pixel, std::vector<double> qu_weights, int n_stokes,
                               int64_t n_sky_pixels, WeightStorage storage = WeightStorage::automatic);
  // (n_samples × 2) cos 2ψ_t, sin 2ψ_t: the one formula for the simulated
  // pointing and for what the export writes, so an import is bit for bit the same.
  static std::vector<double> polariser_weights(std::span<const double> psi_rad);
  // cos 2ψ, sin 2ψ of one angle: the formula polariser_weights applies to each.
  static std::array<double, 2> polariser_weight(double psi_rad) {
    return {std::cos(2.0 * psi_rad), std::sin(2.0 * psi_rad)};
  }

  std::size_t rows() const override { return pixel_.size(); }
  std::size_t cols() const override { return sky_pixels_.size() * static_cast<std::size_t>(n_stokes_); }

  int n_stokes() const { return n_stokes_; }
  std::size_t n_samples() const { return pixel_.size(); }
  std::size_t n_pixels() const { return sky_pixels_.size(); }
  // (n_pixels) HEALPix index of each column block, ascending.
  const std::vector<int64_t>& sky_pixels() const { return sky_pixels_; }
  // (n_samples) local pixel index of each sample, −1 where excluded.
  std::span<const int32_t> pixel_index() const { return pixel_; }
  // cos 2ψ_t, sin 2ψ_t of sample t (IQU only).
  std::array<double, 2> qu_weight(std::size_t t) const {
    const double* w = table_.empty() ? &weights_[2 * t] : &table_[2 * std::size_t{pair_[t]}];
    return {w[0], w[1]};
  }
  // Whether the weights are held as a table of pairs, and how many pairs it has.
  bool weights_in_table() const { return !table_.empty(); }
  std::size_t weight_pairs() const { return table_.size() / 2; }
  // Whether the tabled IQU kernels walk PixelRuns (held where runs average at
  // least PixelRuns::kMinMeanLength samples) rather than the samples.
  bool walks_runs() const { return !runs_.empty(); }
  // Bytes held per sample: pixel index, weights and runs (the table itself excluded).
  double bytes_per_sample() const;
  // A copy with the weights held dense: the reference the table is measured
  // and tested against (its kernels walk the samples).
  Pointing with_dense_weights() const;
  // A copy whose kernels walk the samples, not the runs: the benchmark's
  // before, the tests' reference.
  Pointing without_runs() const;

  // out[t − begin] = (P map)_t for t in [begin, end).  map: (n_pixels × n_stokes).
  void depoint(std::span<const double> map, std::size_t begin, std::size_t end, double* out) const;
  // map += Pᵀ restricted to samples [begin, end); tod[t − begin] is sample t.
  void point_add(const double* tod, std::size_t begin, std::size_t end, std::span<double> map) const;

  // Drops the pixels with drop[p] != 0 (p in the current numbering): their
  // samples get index −1 and the remaining pixels are renumbered in order.
  void remove_pixels(std::span<const char> drop);

 private:
  void apply_impl(std::span<const double> map, std::span<double> tod) const override;
  void apply_transpose_impl(std::span<const double> tod, std::span<double> map) const override;
  // Makes runs_ from pixel_ where the kernels use them (IQU, tabled weights).
  void index_runs();

  friend class PointingBuilder;  // fills the members below (pointing_builder.hpp)

  int n_stokes_ = 1;
  std::vector<int32_t> pixel_;
  std::vector<double> weights_;  // (n_samples × 2) dense cos 2ψ, sin 2ψ, or empty
  std::vector<double> table_;    // (pairs × 2) the distinct cos 2ψ, sin 2ψ, or empty
  std::vector<uint8_t> pair_;    // (n_samples) index into table_ of each sample
  std::vector<int64_t> sky_pixels_;
  PixelRuns runs_;               // of pixel_, or empty
};

}  // namespace mm
