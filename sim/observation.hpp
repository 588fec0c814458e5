#pragma once
// A simulated observation: the scan, the noise model of each stationary
// interval, and the time-ordered data d = P x + n.
#include <cstdint>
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
};

// sky: at the scan's nside (see degrade). noise: one entry per interval.
// Interval j's noise comes from the stream keyed (seed, realisation, j).
Observation observe(Scan scan, const SkyMaps& sky, std::vector<NoiseParams> noise, int n_stokes,
                    const TodOptions& options);

}  // namespace mm::sim
