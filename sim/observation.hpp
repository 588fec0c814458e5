#pragma once
// A simulated observation: the scan, the noise model of each stationary
// interval, and the time-ordered data d = P x + n.
#include <cstdint>
#include <span>
#include <vector>

#include "sim/cmb_sky.hpp"
#include "sim/noise.hpp"
#include "sim/scan.hpp"

namespace mm::sim {

struct Observation {
  Scan scan;
  int n_stokes = 3;                  // 3: I, Q, U; 1: total intensity
  std::vector<NoiseParams> noise;    // (n_intervals) noise model of each interval
  std::vector<double> tod;           // (n_samples) d_t, K_CMB
};

struct TodOptions {
  uint64_t seed = 1;         // the experiment's seed
  uint64_t realisation = 0;  // noise realisation (Monte-Carlo index)
  bool signal = true;        // add P x
  bool noise = true;         // add n
  double glitch_k = 0;       // a flagged sample's (pixel −1) datum: this plus its noise, no sky (sample_flags.hpp)
};

// tod += weight · n, n the noise realisation `realisation` of every interval
// (interval j's from the stream keyed (seed, realisation, scan.first_interval + j)). With weight −1
// it takes a realisation out again, so one TOD buffer can serve a Monte-Carlo
// series of right-hand sides.  tod: (n_samples).
void add_noise(std::span<double> tod, const Scan& scan, const std::vector<NoiseParams>& noise, uint64_t seed,
               uint64_t realisation, double weight = 1.0, int threads = 1);

// The same for a share known by its intervals alone (its samples consumed
// into the pointing as they were simulated). interval_begin: (n_intervals + 1)
// offsets from 0; first_interval: interval 0's index in the whole scan.
// threads: for each interval's draw (sim/noise.hpp; the bits do not depend on it).
void add_noise(std::span<double> tod, std::span<const std::size_t> interval_begin, std::size_t first_interval,
               const std::vector<NoiseParams>& noise, uint64_t seed, uint64_t realisation, double weight = 1.0,
               int threads = 1);

// tod[t] = (P x)_t of the samples of one block: I_p, plus Q_p cos 2ψ_t + U_p sin 2ψ_t
// for n_stokes 3, in that order of additions, which the streamed simulation
// (experiments/run/simulated_share.cpp, from P's weights) keeps, so that both
// make the same TOD bit for bit. sky: at the pixels' nside.
void signal_into(std::span<double> tod, std::span<const int64_t> pixels, std::span<const double> psi_rad,
                 const SkyMaps& sky, int n_stokes);

// sky: at the scan's nside (see degrade). noise: one entry per interval.
// Interval j's noise comes from the stream keyed (seed, realisation, j).
Observation observe(Scan scan, const SkyMaps& sky, std::vector<NoiseParams> noise, int n_stokes,
                    const TodOptions& options);

}  // namespace mm::sim
