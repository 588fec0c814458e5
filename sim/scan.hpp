#pragma once
// The output of a scanning strategy: where each sample points, the polariser
// angle, and the split of the samples into stationary intervals.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mm::sim {

struct Scan {
  int nside = 0;                           // HEALPix resolution of `pixels`, RING ordering
  std::vector<int64_t> pixels;             // (n_samples) pixel seen by each sample
  std::vector<double> psi_rad;             // (n_samples) polariser angle φ_t
  std::vector<std::size_t> interval_begin; // (n_intervals + 1) sample offsets of the stationary intervals

  std::size_t n_samples() const { return pixels.size(); }
  std::size_t n_intervals() const { return interval_begin.size() - 1; }
};

// Sizes of a scan known before anything is allocated (for `mapmaker check`).
struct ScanSize {
  std::size_t samples = 0;
  std::size_t intervals = 0;
  std::size_t pixels_estimate = 0;  // observed pixels, from the covered area
};

}  // namespace mm::sim
