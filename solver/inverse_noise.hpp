#pragma once
// The inverse time-domain noise covariance N⁻¹: block-diagonal, one symmetric
// band-limited Toeplitz block per stationary interval (docs/method.md, "Inverse noise N⁻¹").
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "solver/band_toeplitz.hpp"
#include "solver/fft_plans.hpp"
#include "solver/linear_operator.hpp"

namespace mm {

// The noise power spectral density of one interval, P(f) in K² s at f in Hz.
// P(0) may be infinite (1/f noise): its inverse is then taken as 0.
using PowerSpectrum = std::function<double(double f_hz)>;

struct InverseNoiseRowOptions {
  std::size_t lambda_t = 8192;  // half bandwidth λ_T in samples: lags > λ_T are zero
  bool apodize = false;         // multiply lags by the Gaussian exp(−2 (k/λ_T)²)
};

// First row c_0 … c_λ of the Toeplitz block of an interval of n samples: the
// inverse DFT of t_samp / P(f) on a periodic grid of M = 2^⌈log2 max(n, 4λ_T)⌉
// samples (frequency step 1/(M t_samp)), so white noise gives c_0 = 1/σ².
// λ = min(λ_T, n − 1).
std::vector<double> inverse_noise_row(const PowerSpectrum& psd, double sample_rate_hz, std::size_t n,
                                      const InverseNoiseRowOptions& options);

class InverseNoise final : public LinearOperator {
 public:
  // interval_begin: (n_intervals + 1) sample offsets, ascending, from 0.
  // rows: (n_intervals) first rows of the blocks (see inverse_noise_row).
  // block_length: FFT length for every block, 0 = chosen per block.
  InverseNoise(std::vector<std::size_t> interval_begin, std::vector<std::vector<double>> rows, FftPlanCache& plans,
               std::size_t block_length = 0);

  std::size_t rows() const override { return interval_begin_.back(); }
  std::size_t cols() const override { return rows(); }

  std::size_t n_intervals() const { return blocks_.size(); }
  std::size_t interval_begin(std::size_t j) const { return interval_begin_[j]; }
  std::size_t interval_end(std::size_t j) const { return interval_begin_[j + 1]; }
  const BandToeplitz& block(std::size_t j) const { return blocks_[j]; }
  // c_0 of each interval's block: the diagonal of N⁻¹ there.
  double diagonal(std::size_t j) const { return blocks_[j].row()[0]; }
  // Largest FFT length over the blocks: the buffer size a caller needs.
  std::size_t max_block_length() const { return max_block_length_; }

 private:
  void apply_impl(std::span<const double> x, std::span<double> y) const override;

  std::vector<std::size_t> interval_begin_;
  std::vector<BandToeplitz> blocks_;
  std::size_t max_block_length_ = 1;
};

}  // namespace mm
