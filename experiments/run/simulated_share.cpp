#include "experiments/run/simulated_share.hpp"

#include <stdexcept>
#include <string>

#include "sim/observation.hpp"
#include "solver/pointing_builder.hpp"

namespace mm::exp {

std::vector<sim::NoiseParams> noise_models(const RunSpec& run, std::size_t first_interval, std::size_t intervals) {
  std::vector<sim::NoiseParams> noises;
  for (std::size_t j = 0; j < intervals; ++j)
    noises.push_back({run.noise.sigma2_k2, run.noise.fknee_list[(first_interval + j) % run.noise.fknee_list.size()],
                      run.scan.sample_rate_hz});
  return noises;
}

SimulatedShare simulate_share(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm,
                              MemoryPhases* phases) {
  if (sky.nside != run.scan.nside)
    throw std::invalid_argument("simulate_share: sky nside " + std::to_string(sky.nside) + " differs from the scan's " +
                                std::to_string(run.scan.nside));
  SimulatedShare out;
  out.n_stokes = run.scan.polariser == sim::Polariser::none ? 1 : 3;
  const std::size_t n = share_samples(run.scan, comm.rank(), comm.size());
  PointingBuilder builder(out.n_stokes, 12ll * run.scan.nside * run.scan.nside, WeightStorage::automatic, n);
  out.tod.reserve(n);
  const bool signal = run.sky.enabled;
  out.scan = stream_scan_share(run.scan, comm.rank(), comm.size(),
                               [&](std::span<const int64_t> pixels, std::span<const double> psi) {
                                 builder.add_angles(pixels, psi);
                                 const std::size_t at = out.tod.size();
                                 out.tod.resize(at + pixels.size(), 0.0);
                                 if (signal)
                                   sim::signal_into(std::span<double>(out.tod).subspan(at), pixels, psi, sky,
                                                    out.n_stokes);
                               });
  out.pointing = std::make_unique<Pointing>(builder.finish());
  if (phases) phases->end_phase("scan");
  out.noise = noise_models(run, out.scan.first_interval, out.scan.n_intervals());
  if (run.noise.enabled)
    sim::add_noise(out.tod, out.scan.interval_begin, out.scan.first_interval, out.noise, run.seed,
                   run.noise.realisation);
  if (phases) phases->end_phase("noise");
  return out;
}

}  // namespace mm::exp
