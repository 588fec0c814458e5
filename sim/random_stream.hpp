#pragma once
// Counter-based random numbers keyed by what they belong to (seed,
// realisation, interval, purpose), never by process or thread: sample i of a
// stream is a pure function of its key and i, so an interval's noise does not
// depend on how intervals are shared out (the idea of TOAST's keyed streams).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace mm::sim {

// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class RandomStream {
 public:
  RandomStream(uint64_t seed, uint64_t realisation, uint64_t interval, uint64_t purpose)
      : key_(mix64(mix64(mix64(mix64(seed) ^ realisation) ^ interval) ^ purpose)) {}

  // The i-th uniform in (0, 1) of this stream (53 random bits, never 0 nor 1).
  double uniform(uint64_t i) const {
    const uint64_t bits = mix64(key_ ^ mix64(i)) >> 11;
    // bits + 0.5 is exact below 2^52 and rounds to an integer above; for
    // bits = 2^53 − 1 it rounds to 2^53, which would give 1.0: clamp that value.
    return std::min((static_cast<double>(bits) + 0.5) * 0x1.0p-53, 0x1.fffffffffffffp-1);
  }

  // The i-th pair of independent standard normals (Box–Muller on uniforms 2i, 2i+1).
  void normal_pair(uint64_t i, double& a, double& b) const {
    const double r = std::sqrt(-2.0 * std::log(uniform(2 * i)));
    const double phi = 2.0 * std::numbers::pi * uniform(2 * i + 1);
    a = r * std::cos(phi);
    b = r * std::sin(phi);
  }

 private:
  uint64_t key_;
};

}  // namespace mm::sim
