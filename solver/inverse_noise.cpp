#include "solver/inverse_noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mm {

std::vector<double> inverse_noise_row(const PowerSpectrum& psd, double sample_rate_hz, std::size_t n,
                                      const InverseNoiseRowOptions& options) {
  if (n == 0) throw std::invalid_argument("inverse_noise_row: empty interval");
  if (!(sample_rate_hz > 0)) throw std::invalid_argument("inverse_noise_row: sample rate must be > 0");
  // The band is clipped to the interval (lags ≥ n never meet a sample), and so
  // is the spectrum's grid: 4λ_T points for a λ_T of 2³¹ on a short interval
  // would be 64 GiB for nothing (issue 31).
  const std::size_t lam = std::min(options.lambda_t, n - 1);
  std::size_t m = 1;
  while (m < std::max(n, 4 * lam)) m <<= 1;
  const double t_samp = 1.0 / sample_rate_hz;

  FftBuffer buf(m);
  for (std::size_t k = 0; k <= m / 2; ++k) {
    const double f = static_cast<double>(k) / (static_cast<double>(m) * t_samp);
    const double p = psd(f);
    if (!(p > 0)) throw std::invalid_argument("inverse_noise_row: P(" + std::to_string(f) + " Hz) is not > 0");
    buf.spectrum()[k][0] = std::isinf(p) ? 0.0 : t_samp / p;
    buf.spectrum()[k][1] = 0.0;
  }
  // A one-off transform per interval: an ESTIMATE plan is cheaper than measuring.
  fftw_plan plan = fftw_plan_dft_c2r_1d(static_cast<int>(m), buf.spectrum(), buf.real(), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);

  std::vector<double> row(lam + 1);
  const double scale = 1.0 / static_cast<double>(m);
  for (std::size_t k = 0; k <= lam; ++k) row[k] = buf.real()[k] * scale;
  if (options.apodize && lam > 0) {
    const double width = static_cast<double>(options.lambda_t);
    for (std::size_t k = 1; k <= lam; ++k) {
      const double x = static_cast<double>(k) / width;
      row[k] *= std::exp(-2.0 * x * x);
    }
  }
  return row;
}

InverseNoise::InverseNoise(std::vector<std::size_t> interval_begin, std::vector<std::vector<double>> rows,
                           FftPlanCache& plans, std::size_t block_length)
    : interval_begin_(std::move(interval_begin)) {
  if (interval_begin_.empty() || interval_begin_.front() != 0)
    throw std::invalid_argument("InverseNoise: interval offsets must start at 0");
  if (rows.size() + 1 != interval_begin_.size())
    throw std::invalid_argument("InverseNoise: " + std::to_string(rows.size()) + " rows for " +
                                std::to_string(interval_begin_.size() - 1) + " intervals");
  blocks_.reserve(rows.size());
  for (std::size_t j = 0; j < rows.size(); ++j) {
    if (interval_begin_[j + 1] <= interval_begin_[j])
      throw std::invalid_argument("InverseNoise: interval " + std::to_string(j) + " is empty");
    blocks_.emplace_back(std::move(rows[j]), interval_begin_[j + 1] - interval_begin_[j], plans, block_length);
    max_block_length_ = std::max(max_block_length_, blocks_.back().block_length());
  }
}

void InverseNoise::apply_impl(std::span<const double> x, std::span<double> y) const {
  FftBuffer buffer(max_block_length_);
  for (std::size_t j = 0; j < blocks_.size(); ++j) {
    const std::size_t b = interval_begin_[j], e = interval_begin_[j + 1];
    blocks_[j].apply(x.subspan(b, e - b), y.subspan(b, e - b), buffer);
  }
}

}  // namespace mm
