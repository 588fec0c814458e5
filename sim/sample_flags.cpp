#include "sim/sample_flags.hpp"

#include <algorithm>
#include <cmath>

#include "sim/random_stream.hpp"

namespace mm::sim {

namespace {
// The streams' purposes, apart from the noise's and the sky's.
constexpr uint64_t kGlitchPurpose = 0x666c6167ull;  // "flag"
constexpr uint64_t kChunkPurpose = 0x6368756eull;   // "chun"
}  // namespace

bool is_flagged(const FlagParams& f, uint64_t seed, uint64_t t) {
  if (f.random_fraction > 0 && RandomStream(seed, 0, 0, kGlitchPurpose).uniform(t) < f.random_fraction) return true;
  if (f.chunk_fraction > 0 && f.chunk_samples > 0) {
    // Windows of chunk_samples / chunk_fraction samples, each with one chunk
    // at a uniform offset that keeps the chunk inside the window.
    const double window = static_cast<double>(f.chunk_samples) / std::min(1.0, f.chunk_fraction);
    const auto w = static_cast<uint64_t>(std::floor(static_cast<double>(t) / window));
    const double slack = window - static_cast<double>(f.chunk_samples);
    const double start =
        static_cast<double>(w) * window + std::floor(slack * RandomStream(seed, 0, 0, kChunkPurpose).uniform(w));
    const auto td = static_cast<double>(t);
    if (td >= start && td < start + static_cast<double>(f.chunk_samples)) return true;
  }
  return false;
}

std::size_t flag_pixels(const FlagParams& f, uint64_t seed, std::size_t first_sample, std::span<int64_t> pixels) {
  if (!f.any()) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i)
    if (is_flagged(f, seed, first_sample + i)) {
      pixels[i] = -1;
      ++n;
    }
  return n;
}

}  // namespace mm::sim
