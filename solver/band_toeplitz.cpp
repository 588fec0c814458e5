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
// Cost in ns of processing one block of length L: an r2c + c2r pair plus
// filling the window (the caller's gather, e.g. de-pointing, ~1 ns a sample).
// The FFT costs per sample are FFTW MEASURE plans on the 2-core EPYC machine
// kind, from `mapmaker-bench` ("FFT pair" rows, docs/performance.md); they grow
// faster than log2 L once a transform leaves the caches.
double block_cost_ns(std::size_t L) {
  static constexpr double fft_ns_per_sample[] = {1.77, 2.25, 2.54, 3.02, 3.28, 3.75, 4.06, 4.88, 6.26, 7.30};
  constexpr int first = 12, last = 21;  // log2 L of the table's ends
  const int lg = static_cast<int>(std::lround(std::log2(static_cast<double>(L))));
  double per_sample;
  if (lg < first) per_sample = fft_ns_per_sample[0] * std::max(1, lg) / first;
  else if (lg > last) per_sample = fft_ns_per_sample[last - first] * std::pow(1.2, lg - last);
  else per_sample = fft_ns_per_sample[lg - first];
  constexpr double gather_ns_per_sample = 1.0;
  return static_cast<double>(L) * (per_sample + gather_ns_per_sample);
}
}  // namespace

namespace {
// z[f] *= s[f] for the (L/2 + 1) complex values between the two transforms.
// Cloned for AVX2, picked at load time where the CPU has it: between the two
// transforms of 2^17 points, the generic x86-64 build's SSE2 loop adds
// 0.22–0.30 ns an output sample, the AVX2 clone 0.16–0.22
// (docs/performance.md). Products only, so every clone gives the same bits.
__attribute__((target_clones("avx2", "default"))) void scale_by_spectrum(fftw_complex* __restrict z,
                                                                          const double* __restrict s, std::size_t n) {
  for (std::size_t f = 0; f < n; ++f) {
    z[f][0] *= s[f];
    z[f][1] *= s[f];
  }
}
}  // namespace

std::size_t BandToeplitz::choose_block_length(std::size_t n, std::size_t lambda) {
  if (lambda == 0) return std::min<std::size_t>(std::max<std::size_t>(n, 1), 1u << 16);
  // One block covering everything, or the power of two minimising
  // (number of blocks) × cost of one block.
  const std::size_t single = next_pow2(n + 2 * lambda);
  std::size_t best = single;
  double best_cost = block_cost_ns(single);
  for (std::size_t L = next_pow2(2 * lambda + 2); L < single && L <= (std::size_t{1} << 24); L <<= 1) {
    const std::size_t step = L - 2 * lambda;
    const double blocks = std::ceil(static_cast<double>(n) / static_cast<double>(step));
    const double cost = blocks * block_cost_ns(L);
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
  scale_by_spectrum(buffer.spectrum(), spectrum_.data(), spectrum_.size());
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
