#include "solver/band_toeplitz.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/check.hpp"

namespace mm {

namespace {
std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}
}  // namespace

namespace {
// Relative cost of one real FFT pair of length L: L log2 L, times a penalty for
// transforms that spill out of cache (FFTW's time per sample roughly doubles
// from 2^14 to 2^19 on the 2-core EPYC machines, stack-notes.md).
double fft_pair_cost(std::size_t L) {
  const double lg = std::log2(static_cast<double>(L));
  return static_cast<double>(L) * lg * (1.0 + 0.15 * std::max(0.0, lg - 15.0));
}
}  // namespace

std::size_t BandToeplitz::choose_block_length(std::size_t n, std::size_t lambda) {
  if (lambda == 0) return std::min<std::size_t>(std::max<std::size_t>(n, 1), 1u << 16);
  // One block covering everything, or the power of two minimising
  // (number of blocks) × cost of one FFT pair.
  const std::size_t single = next_pow2(n + 2 * lambda);
  std::size_t best = single;
  double best_cost = fft_pair_cost(single);
  for (std::size_t L = next_pow2(2 * lambda + 2); L < single && L <= (std::size_t{1} << 24); L <<= 1) {
    const std::size_t step = L - 2 * lambda;
    const double blocks = std::ceil(static_cast<double>(n) / static_cast<double>(step));
    const double cost = blocks * fft_pair_cost(L);
    if (cost < best_cost) {
      best_cost = cost;
      best = L;
    }
  }
  return best;
}

BandToeplitz::BandToeplitz(std::vector<double> row, std::size_t n, FftPlanCache& plans, std::size_t block_length)
    : row_(std::move(row)), n_(n) {
  if (row_.empty()) throw std::invalid_argument("BandToeplitz: empty first row");
  if (n_ == 0) throw std::invalid_argument("BandToeplitz: block of order 0");
  if (row_.size() > n_) row_.resize(n_);  // lags ≥ n never meet a sample
  const std::size_t lam = lambda();
  fft_length_ = block_length ? block_length : choose_block_length(n_, lam);
  if (lam == 0) {
    step_ = fft_length_;
    n_blocks_ = (n_ + step_ - 1) / step_;
    return;
  }
  if (fft_length_ <= 2 * lam || (fft_length_ & (fft_length_ - 1)) != 0)
    throw std::invalid_argument("BandToeplitz: FFT length " + std::to_string(fft_length_) +
                                " must be a power of two above 2λ = " + std::to_string(2 * lam));
  step_ = fft_length_ - 2 * lam;
  n_blocks_ = (n_ + step_ - 1) / step_;
  plans_ = &plans.get(fft_length_);

  // Circulant kernel h[d] = c_|d| for |d| ≤ λ (indices mod L); its DFT is real.
  FftBuffer buf(fft_length_);
  std::fill(buf.real(), buf.real() + fft_length_, 0.0);
  buf.real()[0] = row_[0];
  for (std::size_t d = 1; d <= lam; ++d) buf.real()[d] = buf.real()[fft_length_ - d] = row_[d];
  fftw_execute_dft_r2c(plans_->forward, buf.real(), buf.spectrum());
  spectrum_.resize(fft_length_ / 2 + 1);
  const double scale = 1.0 / static_cast<double>(fft_length_);
  for (std::size_t f = 0; f < spectrum_.size(); ++f) spectrum_[f] = buf.spectrum()[f][0] * scale;
}

void BandToeplitz::convolve(const FftBuffer& buffer) const {
  MM_ASSERT(buffer.length() >= fft_length_, "FFT buffer shorter than the block length");
  fftw_execute_dft_r2c(plans_->forward, buffer.real(), buffer.spectrum());
  fftw_complex* z = buffer.spectrum();
  for (std::size_t f = 0; f < spectrum_.size(); ++f) {
    z[f][0] *= spectrum_[f];
    z[f][1] *= spectrum_[f];
  }
  fftw_execute_dft_c2r(plans_->backward, buffer.spectrum(), buffer.real());
}

void BandToeplitz::apply(std::span<const double> x, std::span<double> y, const FftBuffer& buffer) const {
  if (x.size() != n_ || y.size() != n_)
    throw std::invalid_argument("BandToeplitz::apply: vectors of " + std::to_string(x.size()) + " and " +
                                std::to_string(y.size()) + " for order " + std::to_string(n_));
  for (std::size_t k = 0; k < n_blocks_; ++k)
    apply_block(
        k, buffer, [&](std::size_t i0, std::size_t i1, double* dst) { std::copy(x.data() + i0, x.data() + i1, dst); },
        [&](std::size_t i0, std::size_t i1, const double* src) { std::copy(src, src + (i1 - i0), y.data() + i0); });
}

}  // namespace mm
