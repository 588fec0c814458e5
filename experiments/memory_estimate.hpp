#pragma once
// What a run will allocate, from its spec alone (nothing is simulated): used by
// `mapmaker check` to say how much memory a configuration needs.
#include <cstddef>
#include <string>

#include "experiments/make_scan.hpp"
#include "experiments/spec.hpp"
#include "sim/scan.hpp"

namespace mm::exp {

struct MemoryEstimate {
  sim::ScanSize size;
  double simulation_bytes = 0;  // scan + TOD + the noise generator's buffers, at their peak
  double solver_bytes = 0;      // compressed pointing + FFT buffers + pixel-domain vectors
  double sky_bytes = 0;         // a_lm and maps at the sky's nside
  double peak_bytes = 0;        // the largest of the phases, which do not all coexist
};

MemoryEstimate estimate_memory(const RunSpec& run);
std::string human_bytes(double bytes);

}  // namespace mm::exp
