#pragma once
// The scan a ScanSpec describes, and its size known before generating it.
// With several detectors (scan.detectors) the scan is each detector's scan
// one after another: detector d's copy of the pattern's interval i is
// interval d · K + i of the whole scan, K the pattern's intervals, so that
// its noise, flags and MPI share are keyed as any interval's are.
#include <cstddef>
#include <utility>
#include <vector>

#include "experiments/spec/spec.hpp"
#include "sim/scan.hpp"

namespace mm::exp {

// The whole scan's size: the pattern's samples and intervals times the
// detectors; observed pixels estimated from the area the focal plane covers.
sim::ScanSize scan_size(const ScanSpec& s);

// The stationary intervals of the pattern one detector traces (K above).
std::size_t pattern_intervals(const ScanSpec& s);

// Which detector interval `interval` (of the whole scan) belongs to.
std::size_t detector_of_interval(const ScanSpec& s, std::size_t interval);

sim::Scan make_scan(const ScanSpec& s);

// The intervals [first, last) of the whole scan, generated alone (what
// scan_coverage walks one interval at a time).
sim::Scan make_scan_intervals(const ScanSpec& s, std::size_t first, std::size_t last);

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
std::pair<std::size_t, std::size_t> share_intervals(const ScanSpec& s, int rank, int size);

// The samples of process `rank`'s share, known before generating it.
std::size_t share_samples(const ScanSpec& s, int rank, int size);

// The index in the whole scan of the first sample of process `rank`'s share
// (what the simulated flags are keyed by: sim/sample_flags.hpp).
std::size_t share_first_sample(const ScanSpec& s, int rank, int size);

// Process `rank`'s share of the scan among `size`, generated alone and
// streamed to `sink` in blocks: no process generates the pointing of
// intervals it does not hold, nor holds the pointing of its own whole.
ScanShare stream_scan_share(const ScanSpec& s, int rank, int size, const sim::SampleSink& sink);

// The same share held whole, as a Scan (what `export` writes).
sim::Scan make_scan_share(const ScanSpec& s, int rank, int size);

}  // namespace mm::exp
