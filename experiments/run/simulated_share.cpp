#include "experiments/run/simulated_share.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "experiments/spec/knee_frequencies.hpp"
#include "sim/observation.hpp"
#include "solver/pointing_builder.hpp"

namespace mm::exp {

sim::NoiseParams noise_params(const RunSpec& run, double fknee_hz) {
  return {run.noise.sigma2_k2, fknee_hz, run.scan.sample_rate_hz, run.noise.alpha, run.noise.fmin_hz};
}

sim::NoiseParams interval_noise(const RunSpec& run, std::size_t interval) {
  const std::size_t d = detector_of_interval(run.scan, interval);
  const DetectorSpec& detector = run.scan.detectors.at(d);
  const std::size_t in_pattern = interval - d * pattern_intervals(run.scan);
  sim::NoiseParams np = noise_params(run, detector.fknee_hz.value_or(interval_fknee(run, in_pattern)));
  np.sigma2_k2 = detector.sigma2_k2.value_or(np.sigma2_k2);
  np.alpha = detector.alpha.value_or(np.alpha);
  np.fmin_hz = detector.fmin_hz.value_or(np.fmin_hz);
  return np;
}

std::vector<sim::NoiseParams> noise_models(const RunSpec& run, std::size_t first_interval, std::size_t intervals) {
  std::vector<sim::NoiseParams> noises;
  for (std::size_t j = 0; j < intervals; ++j) noises.push_back(interval_noise(run, first_interval + j));
  return noises;
}

SimulatedShare simulate_share(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm,
                              MemoryPhases* phases, const std::function<void()>& sky_used, SkyHolders holders) {
  const bool reads_sky = holders == SkyHolders::every_process || comm.rank() == 0;
  if (reads_sky && sky.nside != run.scan.nside)
    throw std::invalid_argument("simulate_share: sky nside " + std::to_string(sky.nside) + " differs from the scan's " +
                                std::to_string(run.scan.nside));
  SimulatedShare out;
  out.n_stokes = run.scan.polariser == sim::Polariser::none ? 1 : 3;
  const std::size_t n = share_samples(run.scan, comm.rank(), comm.size());
  PointingBuilder builder(out.n_stokes, 12ll * run.scan.nside * run.scan.nside, WeightStorage::automatic, n);
  const sim::FlagParams& flags = run.scan.flags;
  std::size_t next_sample = share_first_sample(run.scan, comm.rank(), comm.size());  // in the whole scan
  std::vector<int64_t> flagged;  // a block's pixels with its flags applied
  out.scan = stream_scan_share(run.scan, comm.rank(), comm.size(),
                               [&](std::span<const int64_t> pixels, std::span<const double> psi) {
                                 if (flags.any()) {
                                   flagged.assign(pixels.begin(), pixels.end());
                                   sim::flag_pixels(flags, run.seed, next_sample, flagged);
                                   pixels = flagged;
                                 }
                                 next_sample += pixels.size();
                                 builder.add_angles(pixels, psi);
                               });
  out.pointing = std::make_unique<Pointing>(builder.finish());
  const Pointing& p = *out.pointing;
  const auto ns = static_cast<std::size_t>(out.n_stokes);
  out.sky_pixels = p.sky_pixels();
  out.sky_at_pixels = sky_at_pixels(sky, holders, out.sky_pixels, out.n_stokes, comm);
  if (sky_used) sky_used();  // `sky` may be gone from here on
  // d_t = I + (Q cos 2ψ + U sin 2ψ), in sim::signal_into's order, with P's
  // weights, the very doubles of cos 2ψ and sin 2ψ: bit for bit its TOD. A
  // flagged sample holds the glitch instead (sim::observe's rule).
  out.tod.assign(p.n_samples(), 0.0);
  const std::span<const int32_t> pix = p.pixel_index();
  for (std::size_t t = 0; t < out.tod.size(); ++t) {
    if (pix[t] < 0) {
      out.tod[t] = flags.glitch_k;
      continue;
    }
    if (!run.sky.enabled) continue;
    const double* x = &out.sky_at_pixels[static_cast<std::size_t>(pix[t]) * ns];
    double d = x[0];
    if (ns == 3) {
      const auto [c, sn] = p.qu_weight(t);
      d += x[1] * c + x[2] * sn;
    }
    out.tod[t] = d;
  }
  if (phases) phases->end_phase("scan");
  out.noise = noise_models(run, out.scan.first_interval, out.scan.n_intervals());
  if (run.noise.enabled)
    sim::add_noise(out.tod, out.scan.interval_begin, out.scan.first_interval, out.noise, run.seed,
                   run.noise.realisation, 1.0, std::max(1, run.solver.threads));
  if (phases) phases->end_phase("noise");
  return out;
}

std::vector<double> input_at(const SimulatedShare& share, std::span<const int64_t> pixels) {
  const auto ns = static_cast<std::size_t>(share.n_stokes);
  std::vector<double> x(pixels.size() * ns);
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const auto at = std::lower_bound(share.sky_pixels.begin(), share.sky_pixels.end(), pixels[k]);
    if (at == share.sky_pixels.end() || *at != pixels[k])
      throw std::logic_error("input_at: pixel " + std::to_string(pixels[k]) + " is not one the share sees");
    const auto j = static_cast<std::size_t>(at - share.sky_pixels.begin());
    std::copy_n(share.sky_at_pixels.begin() + static_cast<long>(j * ns), ns, x.begin() + static_cast<long>(k * ns));
  }
  return x;
}

}  // namespace mm::exp
