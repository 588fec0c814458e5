#pragma once
// One symmetric, band-limited Toeplitz block T (n × n) with first row
// c_0 … c_λ (zero beyond λ), applied by overlap-save FFT convolution.
//
// The product is exact for the Toeplitz (not circulant) matrix: each block of B
// outputs reads the input window [s − λ, s + B + λ), zero outside [0, n), and
// keeps the outputs whose convolution sum never wraps. Cost per block: one r2c
// and one c2r FFT of length L = B + 2λ, precomputed real spectrum.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "solver/fft_plans.hpp"

namespace mm {

class BandToeplitz {
 public:
  // row: (λ + 1) c_0 … c_λ; n: order of the block. block_length: FFT length L
  // (a power of two > 2λ), 0 = chosen for the fewest flops per output.
  BandToeplitz(std::vector<double> row, std::size_t n, FftPlanCache& plans, std::size_t block_length = 0);

  std::size_t size() const { return n_; }
  std::size_t lambda() const { return row_.size() - 1; }
  std::size_t block_length() const { return fft_length_; }
  std::size_t n_blocks() const { return n_blocks_; }
  std::span<const double> row() const { return row_; }

  // Computes outputs [k·B, k·B + B) of y = T x for block k. gather(i0, i1, dst)
  // writes x[i0 … i1) into dst; scatter(i0, i1, src) receives y[i0 … i1).
  // buffer: an FftBuffer of length ≥ block_length(), private to the caller.
  template <class Gather, class Scatter>
  void apply_block(std::size_t k, const FftBuffer& buffer, Gather&& gather, Scatter&& scatter) const;

  // y = T x for plain vectors (y may alias x only through separate buffers).
  void apply(std::span<const double> x, std::span<double> y, const FftBuffer& buffer) const;

  // Flop-model choice of the FFT length for n outputs at half bandwidth λ.
  static std::size_t choose_block_length(std::size_t n, std::size_t lambda);

 private:
  void convolve(const FftBuffer& buffer) const;

  std::vector<double> row_;
  std::size_t n_;
  std::size_t fft_length_ = 1;
  std::size_t step_ = 1;  // B = L − 2λ outputs per block
  std::size_t n_blocks_ = 0;
  std::vector<double> spectrum_;  // (L/2 + 1) real DFT of the circulant kernel, scaled by 1/L
  const FftPlanCache::Plans* plans_ = nullptr;
};

template <class Gather, class Scatter>
void BandToeplitz::apply_block(std::size_t k, const FftBuffer& buffer, Gather&& gather, Scatter&& scatter) const {
  const std::size_t lam = lambda();
  const std::size_t s = k * step_;
  const std::size_t count = std::min(step_, n_ - s);
  if (lam == 0) {  // diagonal: no transform needed
    double* t = buffer.real();
    gather(s, s + count, t);
    for (std::size_t i = 0; i < count; ++i) t[i] *= row_[0];
    scatter(s, s + count, static_cast<const double*>(t));
    return;
  }
  // buffer[j] holds x[s − λ + j]; the window is clipped to [0, n) and zero-padded.
  double* u = buffer.real();
  const std::size_t lo = s >= lam ? s - lam : 0;
  const std::size_t hi = std::min(n_, s + count + lam);
  const std::size_t j0 = lo + lam - s;
  std::fill(u, u + j0, 0.0);
  gather(lo, hi, u + j0);
  std::fill(u + j0 + (hi - lo), u + fft_length_, 0.0);
  convolve(buffer);
  scatter(s, s + count, static_cast<const double*>(u + lam));
}

}  // namespace mm
