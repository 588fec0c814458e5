#pragma once
// Builds P from blocks of samples, in order, as an import reads its files:
// neither the share's int64 pixel indices nor its dense Q, U weights are ever
// held whole. It keeps 4 B a sample for the pixel and, while the data take at
// most Pointing::kMaxWeightPairs distinct weight pairs, 1 B for the pair's
// index (16 B dense from the first pair beyond). The result is the pointing
// Pointing::from_weights makes of all the rows at once, bit for bit.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "solver/pointing.hpp"
#include "solver/weight_pairs.hpp"

namespace mm {

class PointingBuilder {
 public:
  // expected_samples: reserved up front (0: grow as blocks come).
  PointingBuilder(int n_stokes, int64_t n_sky_pixels, WeightStorage storage = WeightStorage::automatic,
                  std::size_t expected_samples = 0);

  // The next rows of P. sky_pixel: (rows) HEALPix index of each, in [0,
  // n_sky_pixels), or kFlaggedPixel for a flagged sample (a zero row). qu_weights: (rows × 2) cos 2ψ, sin 2ψ interleaved for
  // I, Q, U; empty for I.
  void add(std::span<const int64_t> sky_pixel, std::span<const double> qu_weights);
  // The same from the polariser angles (simulated data): each row's weights
  // are Pointing::polariser_weight(ψ), the pointing bit for bit Pointing::build's.
  // psi_rad: (rows), read only for I, Q, U.
  void add_angles(std::span<const int64_t> sky_pixel, std::span<const double> psi_rad);
  std::size_t samples() const { return sky_.size(); }

  // The pointing of every row added; the builder is spent.
  Pointing finish();

 private:
  void add_row(int64_t sky_pixel, const std::array<double, 2>& qu);

  int n_stokes_;
  int64_t n_sky_;
  std::vector<int32_t> sky_;  // HEALPix index of each sample (int32 holds 12 × 8192² − 1)
  WeightPairs pairs_{Pointing::kMaxWeightPairs};
  std::vector<uint8_t> index_;  // each sample's pair, while the table holds
  std::vector<double> dense_;   // (samples × 2) from the first pair beyond the table, or storage dense
  bool dense_mode_ = false;
  // The last angle's bits and weights: runs of one angle are the rule.
  uint64_t last_angle_ = 0;
  std::array<double, 2> last_weight_{};
  bool have_angle_ = false;
};

}  // namespace mm
