#pragma once
// The sky is the slowest thing to simulate and rarely varies across a sweep:
// keep the last one, keyed by everything it depends on. Shared by `run` and
// `export`.
#include <string>

#include "experiments/spec/spec.hpp"
#include "sim/cmb_sky.hpp"

namespace mm::exp {

class SkyCache {
 public:
  // The run's sky at map_nside; zero maps when s.enabled is false.
  const sim::SkyMaps& get(const SkySpec& s, int map_nside);
  // What get() caches under: runs with equal keys share one sky.
  static std::string key(const SkySpec& s, int map_nside);
  // Frees the maps once no coming run needs them (issue 17: a run's map error
  // keeps only its solved pixels, so the full sky need not outlive its TOD).
  void release();

 private:
  std::string key_;
  sim::SkyMaps maps_;
};

}  // namespace mm::exp
