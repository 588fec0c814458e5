#pragma once
// The noise model of sim/noise.hpp (σ², f_knee, α) estimated from a time
// stream: the periodogram of each stationary interval (of its first
// differences, tapered), fitted by maximum (Whittle) likelihood, with the
// errors of the Fisher matrix. So that N⁻¹ can
// be built from the data rather than assumed (issue 30): a real TOD comes
// without a known f_knee. f_min is held at 0 (its effect sits below the
// lowest frequency an interval resolves unless it is above 1/T).
//
// The data should be noise-dominated: the sky's signal in the TOD (a scan
// repeats at its own frequencies) adds to the periodogram. Fit the residual
// d − P m of a first GLS map m (a rough noise guess will do) where it is not;
// a binned map's residual has lost the 1/f noise with the sky (docs/python.md).
#include <cstddef>
#include <span>
#include <vector>

#include "sim/noise.hpp"

namespace mm::sim {

struct NoiseFit {
  NoiseParams params;                       // σ², f_knee, α (sample_rate_hz as given, f_min 0)
  double sigma2_error = 0, fknee_error = 0, alpha_error = 0;  // one standard deviation each
  std::size_t frequencies = 0;              // periodogram points fitted
  int iterations = 0;                       // of the Newton fit
  bool converged = false;
};

// One interval's samples. sample_rate_hz > 0; at least 64 samples. fmax_hz:
// the highest frequency fitted (0: Nyquist). Throws std::invalid_argument
// naming what is wrong.
NoiseFit fit_noise(std::span<const double> tod, double sample_rate_hz, double fmax_hz = 0);

// The same for an interval with samples that are not noise (gap[t] != 0: a
// flagged glitch or cut, a sample a map cannot predict): they are filled by
// linear interpolation between their neighbours (the nearest one's value at
// an end), and since the filled samples carry no white noise, σ² and f_knee
// are scaled back by the filled share f: σ² / (1 − f), f_knee (1 − f)^(1/α)
// (the white level seen is σ² (1 − f), the 1/f level σ² f_knee^α the
// noise's own). filled: where given, set to the samples filled. Throws
// std::invalid_argument when every sample is a gap.  tod, gap: (n).
NoiseFit fit_noise_with_gaps(std::span<const double> tod, std::span<const char> gap, double sample_rate_hz,
                             double fmax_hz = 0, std::size_t* filled = nullptr);

}  // namespace mm::sim
