#include "experiments/run/sky_cache.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "experiments/io/tsv_table.hpp"
#include "experiments/run/validate_problem.hpp"
#include "solver/clock.hpp"

namespace mm::exp {

std::string SkyCache::key(const SkySpec& s, int map_nside) {
  return s.cl_file + "|" + std::to_string(s.nside) + "|" + std::to_string(s.lmax) + "|" + fmt_double(s.fwhm_arcmin) +
         "|" + std::to_string(s.seed) + "|" + std::to_string(map_nside) + "|" + (s.enabled ? "1" : "0");
}

namespace {

// A synthesis that overflows or underflows (a beam of 1e6 arcmin zeroes every
// a_lm and the maps come out NaN) is named by its keys here, not later as a
// NaN in the TOD.
void check_finite(const sim::SkyMaps& m, const SkySpec& s) {
  const char* names[] = {"I", "Q", "U"};
  const std::vector<double>* maps[] = {&m.i, &m.q, &m.u};
  for (int k = 0; k < 3; ++k)
    for (std::size_t p = 0; p < maps[k]->size(); ++p)
      if (!std::isfinite((*maps[k])[p]))
        throw DataError("the simulated sky's " + std::string(names[k]) + " is " + message_number((*maps[k])[p]) +
                        " at pixel " + std::to_string(p) + ": check sky.fwhm_arcmin (" + message_number(s.fwhm_arcmin) +
                        "), sky.lmax and sky.cl_file");
}

}  // namespace

void SkyCache::release() {
  key_.clear();
  maps_ = sim::SkyMaps{};  // assigning a fresh value returns the vectors' memory (clear() would not)
}

const sim::SkyMaps& SkyCache::get(const SkySpec& s, int map_nside) {
  const std::string key = SkyCache::key(s, map_nside);
  if (key == key_) return maps_;
  release();  // the sky before is not held beside its successor's synthesis
  if (s.enabled) {
    const auto t0 = std::chrono::steady_clock::now();
    sim::SkyParams p{s.cl_file, s.nside, s.lmax, s.fwhm_arcmin, s.seed};
    maps_ = sim::simulate_cmb(p, map_nside);
    check_finite(maps_, s);
    spdlog::debug("sky: nside {} → {} in {:.2f} s", s.nside, map_nside, seconds_since(t0));
  } else {
    const auto np = static_cast<std::size_t>(12) * map_nside * map_nside;
    maps_ = sim::SkyMaps{map_nside, std::vector<double>(np), std::vector<double>(np), std::vector<double>(np)};
  }
  key_ = key;
  return maps_;
}

}  // namespace mm::exp
