#include "sim/noise.hpp"

#include <fftw3.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mm::sim {

double NoiseParams::psd(double f_hz) const {
  const double t_samp = 1.0 / sample_rate_hz;
  if (fknee_hz == 0.0) return sigma2_k2 * t_samp;
  if (fmin_hz > 0) {
    const double fa = std::pow(f_hz, alpha);
    return sigma2_k2 * t_samp * (fa + std::pow(fknee_hz, alpha)) / (fa + std::pow(fmin_hz, alpha));
  }
  if (f_hz == 0.0) return std::numeric_limits<double>::infinity();
  const double r = fknee_hz / f_hz;
  // α = 2 as r·r: eq. 13's values bit for bit, whatever pow rounds to.
  return sigma2_k2 * t_samp * (1.0 + (alpha == 2 ? r * r : std::pow(r, alpha)));
}

std::vector<double> simulate_noise(const NoiseParams& params, std::size_t n, const RandomStream& stream) {
  std::vector<double> out(n, 0.0);
  add_simulated_noise(params, out, stream);
  return out;
}

void add_simulated_noise(const NoiseParams& params, std::span<double> out, const RandomStream& stream,
                         double weight, int threads) {
  const std::size_t n = out.size();
  if (n == 0) return;
  std::size_t m = 2;
  while (m < 2 * n) m <<= 1;
  double* buf = fftw_alloc_real(m);
  fftw_complex* spec = fftw_alloc_complex(m / 2 + 1);
  if (!buf || !spec) throw std::bad_alloc();
  // Box–Muller's log, sqrt and sincos are the largest part of a draw (about
  // 30 % of a Monte-Carlo set-up's profile, perf): shared over the threads.
  const auto pairs = static_cast<std::ptrdiff_t>(m / 2);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::ptrdiff_t i = 0; i < pairs; ++i) {
    const auto u = static_cast<std::size_t>(i);
    stream.normal_pair(u, buf[2 * u], buf[2 * u + 1]);
  }

  // One plan at a time: a plan of 2^21 points holds about 35 MiB, as much as
  // both buffers, and the second is made once the first is gone (ESTIMATE
  // plans depend on the sizes alone, so the draw is the same bit for bit).
  const int len = static_cast<int>(m);
  fftw_plan fwd = fftw_plan_dft_r2c_1d(len, buf, spec, FFTW_ESTIMATE);
  fftw_execute(fwd);
  fftw_destroy_plan(fwd);
  // Unit white noise has PSD t_samp; scale each bin by sqrt(P(f) / t_samp).
  const double t_samp = 1.0 / params.sample_rate_hz;
  const double norm = 1.0 / static_cast<double>(m);  // FFTW transforms are unnormalised
  const auto bins = static_cast<std::ptrdiff_t>(m / 2 + 1);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::ptrdiff_t kk = 0; kk < bins; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    const double f = static_cast<double>(k) / (static_cast<double>(m) * t_samp);
    const double p = params.psd(f);
    const double g = std::isinf(p) ? 0.0 : std::sqrt(p / t_samp) * norm;
    spec[k][0] *= g;
    spec[k][1] *= g;
  }
  fftw_plan bwd = fftw_plan_dft_c2r_1d(len, spec, buf, FFTW_ESTIMATE);
  fftw_execute(bwd);
  fftw_destroy_plan(bwd);
  for (std::size_t i = 0; i < n; ++i) out[i] += weight * buf[i];
  fftw_free(buf);
  fftw_free(spec);
}

}  // namespace mm::sim
