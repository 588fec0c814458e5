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
  std::size_t first_interval = 0;          // index of interval 0 in the whole scan (a process's share)

  std::size_t n_samples() const { return pixels.size(); }
  std::size_t n_intervals() const { return interval_begin.size() - 1; }
};

// Intervals [first, last) of a scan, as a scan of their own: the share of one
// process (docs/method.md, "Parallel layout"). Its noise keys stay those of the whole scan.
Scan slice_intervals(const Scan& scan, std::size_t first, std::size_t last);

// Splits n intervals of the given lengths into `parts` contiguous ranges of
// nearly equal sample counts: part r holds [bounds[r], bounds[r + 1]).
// Parts may be empty when there are more parts than intervals.
std::vector<std::size_t> split_intervals(const std::vector<std::size_t>& interval_begin, int parts);

// Sizes of a scan known before anything is allocated (for `mapmaker check`).
struct ScanSize {
  std::size_t samples = 0;
  std::size_t intervals = 0;
  std::size_t pixels_estimate = 0;  // observed pixels, from the covered area
};

}  // namespace mm::sim
