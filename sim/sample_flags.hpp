#pragma once
// Simulated sample flags: what real data lose to glitches (single samples)
// and to long cuts (slews, a bad stretch of a detector). A flagged sample
// gets the pixel solver/pointing.hpp's kFlaggedPixel (−1), so it takes no
// part in the solution (docs/method.md, "Flagged samples"), and its datum
// holds the noise and, instead of the sky, a glitch of glitch_k.
#include <cstddef>
#include <cstdint>
#include <span>

namespace mm::sim {

struct FlagParams {
  double random_fraction = 0;     // each sample flagged alone with this probability
  double chunk_fraction = 0;      // the share of the scan in chunks: one chunk per window of
  std::size_t chunk_samples = 1000;  //   chunk_samples / chunk_fraction samples, at a random place in it
  double glitch_k = 0;            // added to a flagged sample's datum instead of the sky, K
  bool any() const { return random_fraction > 0 || chunk_fraction > 0; }
};

// Whether sample t (its index in the whole scan) is flagged: a function of
// the seed and t alone, so that the flags do not depend on how the samples
// are shared among processes, nor on the noise realisation (every
// realisation of a Monte-Carlo series has the same flags, and A).
bool is_flagged(const FlagParams& f, uint64_t seed, uint64_t t);

// pixels[i] = −1 where sample first_sample + i is flagged; returns how many.
std::size_t flag_pixels(const FlagParams& f, uint64_t seed, std::size_t first_sample, std::span<int64_t> pixels);

}  // namespace mm::sim
