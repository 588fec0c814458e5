#include "sim/observation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mm::sim {

namespace {
constexpr uint64_t kNoisePurpose = 0x6e6f697365;  // "noise"
}

void add_noise(std::span<double> tod, const Scan& scan, const std::vector<NoiseParams>& noise, uint64_t seed,
               uint64_t realisation, double weight) {
  if (tod.size() != scan.n_samples() || noise.size() != scan.n_intervals())
    throw std::invalid_argument("add_noise: TOD or noise models do not match the scan");
  for (std::size_t j = 0; j < scan.n_intervals(); ++j) {
    const std::size_t b = scan.interval_begin[j], e = scan.interval_begin[j + 1];
    const auto n = simulate_noise(noise[j], e - b, RandomStream(seed, realisation, scan.first_interval + j, kNoisePurpose));
    for (std::size_t i = 0; i < n.size(); ++i) tod[b + i] += weight * n[i];
  }
}

Observation observe(Scan scan, const SkyMaps& sky, std::vector<NoiseParams> noise, int n_stokes,
                    const TodOptions& options) {
  if (sky.nside != scan.nside)
    throw std::invalid_argument("observe: sky nside " + std::to_string(sky.nside) + " differs from the scan's " +
                                std::to_string(scan.nside));
  if (noise.size() != scan.n_intervals())
    throw std::invalid_argument("observe: " + std::to_string(noise.size()) + " noise models for " +
                                std::to_string(scan.n_intervals()) + " intervals");
  Observation obs;
  obs.n_stokes = n_stokes;
  obs.tod.assign(scan.n_samples(), 0.0);
  if (options.signal) {
    for (std::size_t t = 0; t < scan.n_samples(); ++t) {
      const auto p = static_cast<std::size_t>(scan.pixels[t]);
      double d = sky.i[p];
      if (n_stokes == 3) d += sky.q[p] * std::cos(2 * scan.psi_rad[t]) + sky.u[p] * std::sin(2 * scan.psi_rad[t]);
      obs.tod[t] = d;
    }
  }
  if (options.noise) add_noise(obs.tod, scan, noise, options.seed, options.realisation);
  obs.scan = std::move(scan);
  obs.noise = std::move(noise);
  return obs;
}

}  // namespace mm::sim
