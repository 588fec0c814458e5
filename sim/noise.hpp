#pragma once
// Stationary 1/f + white noise, P(f) = σ² t_samp (1 + (f_knee / f)²)
// (paper eq. 13), generalised to a slope α and a floor f_min,
//   P(f) = σ² t_samp (f^α + f_knee^α) / (f^α + f_min^α),
// which is eq. 13 for α = 2, f_min = 0 (the defaults), and its Gaussian
// realisations. σ² is the white-noise variance per sample; a detector's NET
// (K √s) gives σ² = NET² · sample_rate.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/random_stream.hpp"

namespace mm::sim {

struct NoiseParams {
  double sigma2_k2 = 8.8e-10;   // white-noise variance per sample σ², K²
  double fknee_hz = 1.0;        // knee frequency, Hz (0: white noise)
  double sample_rate_hz = 50;   // 1 / t_samp, Hz
  double alpha = 2;             // slope of the 1/f part, > 0
  double fmin_hz = 0;           // below it the 1/f part flattens (0: it never does)

  // P(f) in K² s; infinite at f = 0 when f_knee > 0 and f_min = 0.
  double psd(double f_hz) const;
};

// n samples with PSD params.psd. Drawn on a periodic grid of M = 2^⌈log2 2n⌉
// samples, of which the first n are kept, so the interval's two ends are not
// correlated through the wrap. The f = 0 bin is set to zero (the 1/f PSD has no
// finite value there), so each M-sample draw has zero mean.
std::vector<double> simulate_noise(const NoiseParams& params, std::size_t n, const RandomStream& stream);
// out += weight · the same n = out.size() samples, added straight from the
// FFT buffer: no n-sample vector of its own. threads: OpenMP threads for the
// Gaussian draws and the spectrum's scaling, each value a pure function of
// its index, so that any thread count gives the same bits (the FFTs stay on
// one thread for that reason).
void add_simulated_noise(const NoiseParams& params, std::span<double> out, const RandomStream& stream,
                         double weight = 1.0, int threads = 1);

}  // namespace mm::sim
