#include "sim/observation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mm::sim {

namespace {
constexpr uint64_t kNoisePurpose = 0x6e6f697365;  // "noise"
}

void add_noise(std::span<double> tod, const Scan& scan, const std::vector<NoiseParams>& noise, uint64_t seed,
               uint64_t realisation, double weight, int threads) {
  if (tod.size() != scan.n_samples())
    throw std::invalid_argument("add_noise: TOD or noise models do not match the scan");
  add_noise(tod, scan.interval_begin, scan.first_interval, noise, seed, realisation, weight, threads);
}

void add_noise(std::span<double> tod, std::span<const std::size_t> interval_begin, std::size_t first_interval,
               const std::vector<NoiseParams>& noise, uint64_t seed, uint64_t realisation, double weight,
               int threads) {
  if (interval_begin.empty() || tod.size() != interval_begin.back() || noise.size() + 1 != interval_begin.size())
    throw std::invalid_argument("add_noise: TOD or noise models do not match the scan");
  for (std::size_t j = 0; j + 1 < interval_begin.size(); ++j) {
    const std::size_t b = interval_begin[j], e = interval_begin[j + 1];
    add_simulated_noise(noise[j], tod.subspan(b, e - b),
                        RandomStream(seed, realisation, first_interval + j, kNoisePurpose), weight, threads);
  }
}

void signal_into(std::span<double> tod, std::span<const int64_t> pixels, std::span<const double> psi_rad,
                 const SkyMaps& sky, int n_stokes) {
  for (std::size_t t = 0; t < pixels.size(); ++t) {
    if (pixels[t] < 0) continue;  // flagged: no sky
    const auto p = static_cast<std::size_t>(pixels[t]);
    double d = sky.i[p];
    if (n_stokes == 3) d += sky.q[p] * std::cos(2 * psi_rad[t]) + sky.u[p] * std::sin(2 * psi_rad[t]);
    tod[t] = d;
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
  if (options.signal) signal_into(obs.tod, scan.pixels, scan.psi_rad, sky, n_stokes);
  for (std::size_t t = 0; t < scan.pixels.size(); ++t)
    if (scan.pixels[t] < 0) obs.tod[t] = options.glitch_k;
  if (options.noise) add_noise(obs.tod, scan, noise, options.seed, options.realisation);
  obs.scan = std::move(scan);
  obs.noise = std::move(noise);
  return obs;
}

}  // namespace mm::sim
