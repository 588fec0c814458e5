#pragma once
// The scan a ScanSpec describes, and its size known before generating it.
#include <algorithm>
#include <utility>
#include <vector>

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

// Where process `rank`'s share of a scan lies, and its shape: the scan with
// its samples consumed (by stream_scan_share's sink) rather than held.
struct ScanShare {
  int nside = 0;
  std::size_t first_interval = 0;           // in the whole scan
  std::vector<std::size_t> interval_begin;  // (intervals + 1) offsets from 0
  std::size_t n_samples() const { return interval_begin.back(); }
  std::size_t n_intervals() const { return interval_begin.size() - 1; }
};

// The intervals [first, last) of process `rank`'s share among `size`,
// balanced by samples (docs/method.md, "Parallel layout").
inline std::pair<std::size_t, std::size_t> share_intervals(const ScanSpec& s, int rank, int size) {
  const sim::ScanSize whole = scan_size(s);
  if (size == 1) return {0, whole.intervals};
  // The intervals of a scan are of equal length (one, or one per circle pass).
  const std::size_t per_interval = whole.samples / std::max<std::size_t>(1, whole.intervals);
  std::vector<std::size_t> begin(whole.intervals + 1);
  for (std::size_t j = 0; j <= whole.intervals; ++j) begin[j] = j * per_interval;
  const auto bounds = sim::split_intervals(begin, size);
  return {bounds[static_cast<std::size_t>(rank)], bounds[static_cast<std::size_t>(rank) + 1]};
}

// The samples of process `rank`'s share, known before generating it.
inline std::size_t share_samples(const ScanSpec& s, int rank, int size) {
  const sim::ScanSize whole = scan_size(s);
  const auto [first, last] = share_intervals(s, rank, size);
  return (last - first) * (whole.samples / std::max<std::size_t>(1, whole.intervals));
}

// The index in the whole scan of the first sample of process `rank`'s share
// (what the simulated flags are keyed by: sim/sample_flags.hpp).
inline std::size_t share_first_sample(const ScanSpec& s, int rank, int size) {
  const sim::ScanSize whole = scan_size(s);
  return share_intervals(s, rank, size).first * (whole.samples / std::max<std::size_t>(1, whole.intervals));
}

// Process `rank`'s share of the scan among `size`, generated alone and
// streamed to `sink` in blocks: no process generates the pointing of
// intervals it does not hold, nor holds the pointing of its own whole.
inline ScanShare stream_scan_share(const ScanSpec& s, int rank, int size, const sim::SampleSink& sink) {
  const auto [first, last] = share_intervals(s, rank, size);
  ScanShare share{s.nside, first, {0}};
  if (s.type != "grid")
    share.interval_begin = sim::circle_scan_blocks(s.circles, s.polariser, first, last, sink);
  else if (first < last)  // the grid is one interval: all of it, or nothing
    share.interval_begin = sim::grid_scan_blocks(s.grid, s.polariser, sink);
  return share;
}

// The same share held whole, as a Scan (what `export` writes).
inline sim::Scan make_scan_share(const ScanSpec& s, int rank, int size) {
  sim::Scan scan;
  scan.pixels.reserve(share_samples(s, rank, size));
  scan.psi_rad.reserve(scan.pixels.capacity());
  const ScanShare share = stream_scan_share(s, rank, size, sim::append_to(scan));
  scan.nside = share.nside;
  scan.first_interval = share.first_interval;
  scan.interval_begin = share.interval_begin;
  return scan;
}

}  // namespace mm::exp
