#pragma once
// The pixels a run will exclude, known from its scan alone: what `check`
// reports before anything is solved. The rule is the solver's own
// (solver/block_diagonal.hpp: a pixel whose I, Q, U block has rcond below
// solver.rcond_threshold), with each interval's N⁻¹ diagonal as weight; the
// scan is generated one interval at a time, so no TOD and no whole pointing is
// held.
#include <cstddef>
#include <string>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

struct ScanCoverage {
  std::size_t observed = 0;  // pixels hit at least once
  std::size_t excluded = 0;  // of those, the ones the solve will drop
  // False for a scan too large to walk here (kMostCountedSamples in all, or
  // an interval of more than kMostIntervalSamples, whose pointing is held):
  // why_not says which; the run counts its own pixels exactly.
  bool counted = true;
  std::string why_not;
  double excluded_percent() const { return observed > 0 ? 100.0 * static_cast<double>(excluded) / static_cast<double>(observed) : 0.0; }
};

// The largest scans scan_coverage walks: about 3 minutes of `check` on
// this project's 2-core VM at 1e9 samples (2 s per 1e7), and 1.6 GB of one
// interval's pointing at 1e8.
inline constexpr double kMostCountedSamples = 1e9;
inline constexpr double kMostIntervalSamples = 1e8;

// For a simulated run (not input.dir); total intensity excludes nothing.
ScanCoverage scan_coverage(const RunSpec& run);

// Above this share of the observed pixels excluded, run and check warn and
// name the likely causes (the schedules themselves never alias: sim/polariser.hpp).
inline constexpr double kExcludedWarnPercent = 0.5;
// The warning's text: "excluded E of O observed pixels (P %, rcond < T): …".
std::string excluded_pixels_warning(std::size_t excluded, std::size_t observed, double rcond_threshold);

}  // namespace mm::exp
