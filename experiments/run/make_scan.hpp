#pragma once
// The scan a ScanSpec describes, and its size known before generating it.
#include "experiments/spec/spec.hpp"
#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"

namespace mm::exp {

inline sim::ScanSize scan_size(const ScanSpec& s) {
  if (s.type == "grid") return sim::grid_scan_size(s.grid, s.polariser);
  return sim::circle_scan_size(s.circles, s.polariser);
}

inline sim::Scan make_scan(const ScanSpec& s) {
  if (s.type == "grid") return sim::grid_scan(s.grid, s.polariser);
  return sim::circle_scan(s.circles, s.polariser);
}

// Process `rank`'s share of the scan among `size` (intervals balanced by
// samples, docs/method.md, "Parallel layout"), generated alone: no process builds the
// pointing of intervals it does not hold.
inline sim::Scan make_scan_share(const ScanSpec& s, int rank, int size) {
  if (size == 1) return make_scan(s);
  const sim::ScanSize whole = scan_size(s);
  // The intervals of a scan are of equal length (one, or one per circle pass).
  std::vector<std::size_t> begin(whole.intervals + 1);
  for (std::size_t j = 0; j <= whole.intervals; ++j) begin[j] = j * (whole.samples / whole.intervals);
  const auto bounds = sim::split_intervals(begin, size);
  const auto first = bounds[static_cast<std::size_t>(rank)], last = bounds[static_cast<std::size_t>(rank) + 1];
  if (s.type != "grid") return sim::circle_scan(s.circles, s.polariser, first, last);
  if (first < last) return sim::grid_scan(s.grid, s.polariser);  // one interval: all of it
  sim::Scan empty;
  empty.nside = s.nside;
  empty.first_interval = first;
  empty.interval_begin = {0};
  return empty;
}

}  // namespace mm::exp
