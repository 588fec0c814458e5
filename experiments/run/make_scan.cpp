#include "experiments/run/make_scan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"

namespace mm::exp {

namespace {

sim::ScanSize pattern_size(const ScanSpec& s) {
  if (s.type == "grid") return sim::grid_scan_size(s.grid, s.polariser);
  return sim::circle_scan_size(s.circles, s.polariser);
}

// The largest offset of any detector from the boresight, degrees.
double focal_plane_radius_deg(const ScanSpec& s) {
  double r = 0;
  for (const DetectorSpec& d : s.detectors) r = std::max(r, std::hypot(d.pointing.offset_x_deg, d.pointing.offset_y_deg));
  return r;
}

// The pattern's intervals [first, last) as `detector` traces them, to
// `sink`; returns their (last − first + 1) offsets from 0.
std::vector<std::size_t> pattern_blocks(const ScanSpec& s, const sim::Detector& detector, std::size_t first,
                                        std::size_t last, const sim::SampleSink& sink) {
  if (s.type != "grid") return sim::circle_scan_blocks(s.circles, s.polariser, first, last, sink, detector);
  if (first == last) return {0};  // the grid is one interval: all of it, or nothing
  return sim::grid_scan_blocks(s.grid, s.polariser, sink, detector);
}

// The whole scan's intervals [first, last), detector after detector.
std::vector<std::size_t> scan_blocks(const ScanSpec& s, std::size_t first, std::size_t last,
                                     const sim::SampleSink& sink) {
  const std::size_t k = pattern_intervals(s);
  std::vector<std::size_t> begin{0};
  for (std::size_t d = first / k; d < s.detectors.size() && d * k < last; ++d) {
    const std::size_t lo = std::max(first, d * k) - d * k, hi = std::min(last, (d + 1) * k) - d * k;
    const std::vector<std::size_t> part = pattern_blocks(s, s.detectors[d].pointing, lo, hi, sink);
    const std::size_t offset = begin.back();
    for (std::size_t j = 1; j < part.size(); ++j) begin.push_back(offset + part[j]);
  }
  return begin;
}

std::size_t samples_per_interval(const sim::ScanSize& whole) {
  // The intervals of a scan are of equal length (one, or one per circle pass).
  return whole.samples / std::max<std::size_t>(1, whole.intervals);
}

}  // namespace

std::size_t pattern_intervals(const ScanSpec& s) { return std::max<std::size_t>(1, pattern_size(s).intervals); }

std::size_t detector_of_interval(const ScanSpec& s, std::size_t interval) { return interval / pattern_intervals(s); }

sim::ScanSize scan_size(const ScanSpec& s) {
  sim::ScanSize size = pattern_size(s);
  const std::size_t n = s.detectors.size();
  size.samples *= n;
  size.intervals *= n;
  const double r = focal_plane_radius_deg(s);
  if (r > 0) {
    // Offsets widen what the pattern covers by about 2r across: for the
    // grid the patch's side, for circles the ring one circle draws (one
    // pixel wide, or its swept band); at most n times the boresight's.
    const double pixel_deg = 180.0 / std::numbers::pi * std::sqrt(4 * std::numbers::pi / (12.0 * s.nside * s.nside));
    const double across = s.type == "grid" ? s.grid.patch_deg : pixel_deg;
    const double grown = static_cast<double>(size.pixels_estimate) * (1 + 2 * r / across);
    size.pixels_estimate = static_cast<std::size_t>(std::min(grown, static_cast<double>(size.pixels_estimate * n)));
  }
  return size;
}

sim::Scan make_scan(const ScanSpec& s) { return make_scan_intervals(s, 0, scan_size(s).intervals); }

sim::Scan make_scan_intervals(const ScanSpec& s, std::size_t first, std::size_t last) {
  sim::Scan scan;
  scan.nside = s.nside;
  scan.first_interval = first;
  const std::size_t n = (last - first) * samples_per_interval(scan_size(s));
  scan.pixels.reserve(n);
  scan.psi_rad.reserve(n);
  scan.interval_begin = scan_blocks(s, first, last, sim::append_to(scan));
  return scan;
}

std::pair<std::size_t, std::size_t> share_intervals(const ScanSpec& s, int rank, int size) {
  const sim::ScanSize whole = scan_size(s);
  if (size == 1) return {0, whole.intervals};
  const std::size_t per_interval = samples_per_interval(whole);
  std::vector<std::size_t> begin(whole.intervals + 1);
  for (std::size_t j = 0; j <= whole.intervals; ++j) begin[j] = j * per_interval;
  const auto bounds = sim::split_intervals(begin, size);
  return {bounds[static_cast<std::size_t>(rank)], bounds[static_cast<std::size_t>(rank) + 1]};
}

std::size_t share_samples(const ScanSpec& s, int rank, int size) {
  const auto [first, last] = share_intervals(s, rank, size);
  return (last - first) * samples_per_interval(scan_size(s));
}

std::size_t share_first_sample(const ScanSpec& s, int rank, int size) {
  return share_intervals(s, rank, size).first * samples_per_interval(scan_size(s));
}

ScanShare stream_scan_share(const ScanSpec& s, int rank, int size, const sim::SampleSink& sink) {
  const auto [first, last] = share_intervals(s, rank, size);
  return {s.nside, first, scan_blocks(s, first, last, sink)};
}

sim::Scan make_scan_share(const ScanSpec& s, int rank, int size) {
  const auto [first, last] = share_intervals(s, rank, size);
  return make_scan_intervals(s, first, last);
}

}  // namespace mm::exp
