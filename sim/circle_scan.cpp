#include "sim/circle_scan.hpp"

#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/vec3.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace mm::sim {

namespace {
constexpr double deg = std::numbers::pi / 180.0;

// Calls f(direction, motion, track position) for every sample of the circle
// passes [first, last) (a pass: one circle in one repetition, all its
// revolutions), in time order; motion is the unit tangent the boresight moves
// along. The track is the circle; each revolution retraces it.
template <class F>
void for_each_sample(const CircleScanParams& p, std::size_t first, std::size_t last, F&& f) {
  const std::size_t s = p.samples_per_revolution;
  const auto revs = static_cast<std::size_t>(p.revolutions);
  const double rho = p.radius_deg * deg;
  for (std::size_t pass = first; pass < last; ++pass) {
    const int c = static_cast<int>(pass % static_cast<std::size_t>(p.circles));
    const int rep = static_cast<int>(pass / static_cast<std::size_t>(p.circles));
    const double lon = circle_centre_lon_deg(p, c) * deg;
    // Centre on the equator; e1 towards the north pole, e2 eastwards.
    const vec3 centre(std::cos(lon), std::sin(lon), 0.0), e1(0.0, 0.0, 1.0), e2(-std::sin(lon), std::cos(lon), 0.0);
    TrackPosition at{.first_segment = static_cast<std::size_t>(c) * revs, .repetition = rep};
    for (at.retrace = 0; at.retrace < revs; ++at.retrace)
      for (at.along = 0; at.along < s; ++at.along) {
        const double phi = 2 * std::numbers::pi * static_cast<double>(at.along) / static_cast<double>(s);
        const double cp = std::cos(phi), sp = std::sin(phi);
        const vec3 dir = centre * std::cos(rho) + (e1 * cp + e2 * sp) * std::sin(rho);
        f(dir, e2 * cp - e1 * sp, at);
      }
  }
}

std::size_t passes(const CircleScanParams& p, Polariser polariser) {
  return static_cast<std::size_t>(scan_repetitions(polariser)) * static_cast<std::size_t>(p.circles);
}
}  // namespace

CircleScanParams CircleScanParams::small_circles() { return CircleScanParams{}; }

CircleScanParams CircleScanParams::big_circles() {
  // The paper's case 3 has 2048 circles of ≈ 1e6 samples (62,500 per
  // revolution) at nside 512; these defaults keep its structure at a size this
  // machine solves in seconds: 64 circles × 16 revolutions × 8192 samples =
  // 8.4e6 at nside 256. (Fewer samples per revolution at nside 512 leave most
  // pixels crossed by two or three samples, too few angles for I, Q and U.)
  CircleScanParams p;
  p.nside = 256;
  p.circles = 64;
  p.revolutions = 16;
  p.samples_per_revolution = 8192;
  p.radius_deg = 30.0;
  p.centres_span_deg = 180.0;
  p.interval_per_circle = true;
  return p;
}

namespace {
// The circles whose centres share centres_span_deg evenly.
int spanning_circles(const CircleScanParams& p) {
  return p.layout == CircleLayout::consecutive ? p.pattern_circles : p.circles;
}
}  // namespace

double circle_length_deg(double radius_deg) { return 360.0 * std::sin(radius_deg * deg); }

double circle_centre_lon_deg(const CircleScanParams& p, int c) {
  const int n = spanning_circles(p);
  const double step = p.centres_span_deg >= 360.0 ? 360.0 / n : (n > 1 ? p.centres_span_deg / (n - 1) : 0.0);
  return p.first_centre_lon_deg + step * c;
}

ScanSize circle_scan_size(const CircleScanParams& p, Polariser polariser) {
  ScanSize s;
  const auto reps = static_cast<std::size_t>(scan_repetitions(polariser));
  s.samples = reps * static_cast<std::size_t>(p.circles) * static_cast<std::size_t>(p.revolutions) *
              p.samples_per_revolution;
  s.intervals = p.interval_per_circle ? reps * static_cast<std::size_t>(p.circles) : 1;
  // A ring one pixel wide per circle, at most the whole band the circles
  // cover, and, for the consecutive layout, whose circles lie a fraction of a
  // pixel apart and share most pixels, at most the area one ring sweeps as
  // its centre moves across the covered longitudes.
  const double pixel = std::sqrt(4 * std::numbers::pi / (12.0 * p.nside * p.nside));
  const double ring = 2 * std::numbers::pi * std::sin(p.radius_deg * deg) * pixel;
  // The longitudes the centres cover: all of centres_span_deg when spread, the
  // first circles' share of it when consecutive.
  const double covered = p.layout == CircleLayout::spread
                             ? p.centres_span_deg
                             : circle_centre_lon_deg(p, p.circles - 1) - circle_centre_lon_deg(p, 0);
  const double band = 2 * std::sin(p.radius_deg * deg) * std::min(2 * std::numbers::pi, (covered + 2 * p.radius_deg) * deg);
  const double swept = p.layout == CircleLayout::spread ? band : ring + 4 * std::sin(p.radius_deg * deg) * covered * deg;
  s.pixels_estimate = static_cast<std::size_t>(std::min({ring * p.circles, band, swept}) / (pixel * pixel));
  return s;
}

Scan circle_scan(const CircleScanParams& p, Polariser polariser) {
  return circle_scan(p, polariser, 0, circle_scan_size(p, polariser).intervals);
}

Scan circle_scan(const CircleScanParams& p, Polariser polariser, std::size_t first, std::size_t last,
                 const Detector& detector) {
  Scan scan;
  scan.nside = p.nside;
  scan.first_interval = first;
  const std::size_t per_pass = static_cast<std::size_t>(p.revolutions) * p.samples_per_revolution;
  const std::size_t n_pass = p.interval_per_circle ? last - first : (first < last ? passes(p, polariser) : 0);
  scan.pixels.reserve(n_pass * per_pass);
  scan.psi_rad.reserve(n_pass * per_pass);
  scan.interval_begin = circle_scan_blocks(p, polariser, first, last, append_to(scan), detector);
  return scan;
}

std::vector<std::size_t> circle_scan_blocks(const CircleScanParams& p, Polariser polariser, std::size_t first,
                                            std::size_t last, const SampleSink& sink, const Detector& detector) {
  const ScanSize size = circle_scan_size(p, polariser);
  if (first > last || last > size.intervals)
    throw std::invalid_argument("circle_scan: intervals [" + std::to_string(first) + ", " + std::to_string(last) +
                                ") of " + std::to_string(size.intervals));
  // Intervals are passes when there is one per circle (and repetition), else
  // the single interval is the whole scan.
  const std::size_t pass_lo = p.interval_per_circle ? first : 0;
  const std::size_t pass_hi = p.interval_per_circle ? last : (first < last ? passes(p, polariser) : 0);
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  const std::size_t per_pass = static_cast<std::size_t>(p.revolutions) * p.samples_per_revolution;
  SampleBlocks blocks(sink);
  // The spinning focal plane's frame: x along the motion, y to its left.
  for_each_sample(p, pass_lo, pass_hi, [&](const vec3& dir, const vec3& motion, const TrackPosition& at) {
    const vec3 seen = detector.at_boresight() ? dir : detector_direction(detector, dir, motion, crossprod(dir, motion));
    blocks.push(hp.vec2pix(seen), detector_psi(detector, polariser_angle(polariser, at)));
  });
  const std::size_t n = blocks.finish();
  std::vector<std::size_t> begin{0};
  if (p.interval_per_circle)
    for (std::size_t j = 1; j <= last - first; ++j) begin.push_back(j * per_pass);
  else if (last > first)
    begin.push_back(n);
  return begin;
}

std::size_t count_observed_pixels(const CircleScanParams& p, std::span<const Detector> detectors) {
  const Healpix_Base hp(p.nside, RING, SET_NSIDE);
  std::vector<bool> seen(static_cast<std::size_t>(hp.Npix()), false);
  // Repetitions and revolutions retrace the same directions: one of each suffices.
  CircleScanParams once = p;
  once.revolutions = 1;
  const Detector boresight;
  for (const Detector& d : detectors.empty() ? std::span<const Detector>(&boresight, 1) : detectors)
    for_each_sample(once, 0, static_cast<std::size_t>(once.circles),
                    [&](const vec3& dir, const vec3& motion, const TrackPosition&) {
                      seen[static_cast<std::size_t>(hp.vec2pix(detector_direction(d, dir, motion, crossprod(dir, motion))))] = true;
                    });
  std::size_t n = 0;
  for (bool b : seen) n += b ? 1 : 0;
  return n;
}

}  // namespace mm::sim
