#include "sim/grid_scan.hpp"

#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/pointing.h>
#include <healpix_cxx/vec3.h>

#include <cmath>
#include <numbers>

namespace mm::sim {

namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

std::size_t samples_per_line(const GridScanParams& p) {
  const double step_deg = p.scan_speed_deg_s / p.sample_rate_hz;
  return static_cast<std::size_t>(std::max(1.0, std::round(p.patch_deg / step_deg)));
}

ScanSize grid_scan_size(const GridScanParams& p, Polariser polariser) {
  ScanSize s;
  s.samples = static_cast<std::size_t>(scan_repetitions(polariser)) * static_cast<std::size_t>(p.passes) *
              static_cast<std::size_t>(p.lines) * samples_per_line(p);
  s.intervals = 1;
  // Solid angle of the lon/lat patch over the pixel solid angle.
  const double half = 0.5 * p.patch_deg * deg;
  const double lat0 = p.center_lat_deg * deg;
  const double area = 2 * half * (std::sin(lat0 + half) - std::sin(lat0 - half));
  const double pixel_area = 4 * std::numbers::pi / (12.0 * p.nside * p.nside);
  s.pixels_estimate = static_cast<std::size_t>(area / pixel_area);
  return s;
}

Scan grid_scan(const GridScanParams& p, Polariser polariser, const Detector& detector) {
  Scan scan;
  scan.nside = p.nside;
  const std::size_t total = grid_scan_size(p, polariser).samples;
  scan.pixels.reserve(total);
  scan.psi_rad.reserve(total);
  scan.interval_begin = grid_scan_blocks(p, polariser, append_to(scan), detector);
  return scan;
}

namespace {
// The pixel a detector sees while the boresight points at (lon, lat), in
// the telescope's frame that does not turn with the scan: x east, y north.
// The boresight keeps the angles' own pixel lookup.
int64_t seen_pixel(const Healpix_Base& hp, const Detector& detector, double lon_rad, double lat_rad) {
  if (detector.at_boresight()) return hp.ang2pix(pointing(std::numbers::pi / 2 - lat_rad, lon_rad));
  const double cl = std::cos(lon_rad), sl = std::sin(lon_rad), cb = std::cos(lat_rad), sb = std::sin(lat_rad);
  const vec3 b(cb * cl, cb * sl, sb), east(-sl, cl, 0.0), north(-sb * cl, -sb * sl, cb);
  return hp.vec2pix(detector_direction(detector, b, east, north));
}
}  // namespace

std::vector<std::size_t> grid_scan_blocks(const GridScanParams& p, Polariser polariser, const SampleSink& sink,
                                          const Detector& detector) {
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const std::size_t per_line = samples_per_line(p);
  const int reps = scan_repetitions(polariser);
  SampleBlocks blocks(sink);

  const double half = 0.5 * p.patch_deg;
  const double spacing = p.patch_deg / p.lines;
  const double step = p.patch_deg / static_cast<double>(per_line);
  // A track is one line in one orientation: pass p retraces the lines of pass p − 2.
  const auto lines = static_cast<std::size_t>(p.lines);
  TrackPosition at;
  for (at.repetition = 0; at.repetition < reps; ++at.repetition)
    for (int pass = 0; pass < p.passes; ++pass)
      for (int line = 0; line < p.lines; ++line) {
        const double across = -half + (line + 0.5) * spacing;
        const bool forward = (line % 2) == 0;
        at.first_segment = static_cast<std::size_t>(pass % 2) * lines + static_cast<std::size_t>(line);
        at.retrace = static_cast<std::size_t>(pass / 2);
        for (std::size_t i = 0; i < per_line; ++i) {
          at.along = i;
          const double k = forward ? static_cast<double>(i) : static_cast<double>(per_line - 1 - i);
          const double along = -half + (k + 0.5) * step;
          const bool rows = (pass % 2) == 0;  // rows: constant latitude
          const double lon = p.center_lon_deg + (rows ? along : across);
          const double lat = p.center_lat_deg + (rows ? across : along);
          double phi = lon * deg;
          if (phi < 0) phi += 2 * std::numbers::pi;
          blocks.push(seen_pixel(hp, detector, phi, lat * deg), detector_psi(detector, polariser_angle(polariser, at)));
        }
      }
  return {0, blocks.finish()};
}

}  // namespace mm::sim
