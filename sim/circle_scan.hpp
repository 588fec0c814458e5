#pragma once
// Cases 2 and 3 of the paper: circles on the sky whose centres lie along a
// great circle (the equator here), scanned one after another ("left to right",
// increasing longitude of the centre), each several times before moving on.
//
//   small circles (case 2): 128 circles of 15° diameter, each scanned 4 times
//     with 3906 samples a revolution (2.0e6 samples), centres over 75° of the
//     equator: 20550 pixels at nside 256 (paper: 20585); one stationary interval.
//   big circles (case 3): 2048 circles of 30° opening angle (radius), each
//     scanned 16 times with 62,500 samples a revolution (2.0e9 samples), centres
//     over 180° of the equator: 999,194 pixels at nside 512 (paper: 998,836);
//     one stationary interval per circle (per circle and repetition with the
//     slow polariser). big_circles() scales the circles and samples down.
#include <cstddef>
#include <span>
#include <vector>

#include "sim/detector.hpp"
#include "sim/polariser.hpp"
#include "sim/scan.hpp"

namespace mm::sim {

// How the centres of `circles` circles are placed along centres_span_deg:
// spread: the circles themselves span it, evenly; consecutive: they are the
// first `circles` of a pattern of pattern_circles circles that spans it (the
// paper's case 3: K = 32 … 2048 are the first K of 2048 circles scanned one
// after another, section 5.1 and figure 3).
enum class CircleLayout { spread, consecutive };

struct CircleScanParams {
  int nside = 256;                          // HEALPix resolution of the map
  int circles = 128;                        // number of circles
  int revolutions = 4;                      // scans of each circle before moving on
  std::size_t samples_per_revolution = 3906;
  double radius_deg = 7.5;                  // angular radius (opening angle) of each circle
  double centres_span_deg = 75.0;           // longitude range of the centres (360: all round)
  double first_centre_lon_deg = 0.0;        // longitude of the first centre
  CircleLayout layout = CircleLayout::spread;
  int pattern_circles = 2048;               // consecutive: circles of the whole pattern (>= circles)
  bool interval_per_circle = false;         // one stationary interval per circle (else one in all)

  static CircleScanParams small_circles();  // the paper's case 2 defaults
  static CircleScanParams big_circles();    // the paper's case 3 scaled down (64 circles, nside 256; see the .cpp)
};

ScanSize circle_scan_size(const CircleScanParams& p, Polariser polariser);
Scan circle_scan(const CircleScanParams& p, Polariser polariser);
// Only the stationary intervals [first, last) of that scan, generated alone
// (one process's share): the same samples, angles and noise keys as in the
// whole scan (Scan::first_interval = first).
// detector: whose samples (the boresight's by default).
Scan circle_scan(const CircleScanParams& p, Polariser polariser, std::size_t first, std::size_t last,
                 const Detector& detector = {});

// The same samples streamed to a sink in blocks (scan.hpp) instead of held:
// returns the intervals' (last − first + 1) offsets from 0.
std::vector<std::size_t> circle_scan_blocks(const CircleScanParams& p, Polariser polariser, std::size_t first,
                                            std::size_t last, const SampleSink& sink, const Detector& detector = {});

// Distinct pixels the scan observes, computed by streaming the pointing into a
// bitmap: no per-sample array is allocated (table 1 at case 3's full size).
// detectors: whose pixels are counted together (none: the boresight's).
std::size_t count_observed_pixels(const CircleScanParams& p, std::span<const Detector> detectors = {});

// Centre (longitude, degrees) of circle c: centres evenly spaced over the span.
double circle_centre_lon_deg(const CircleScanParams& p, int c);

// The length on the sky of a circle of angular radius radius_deg: 360° sin r,
// degrees (what a scan speed along the circle is measured against).
double circle_length_deg(double radius_deg);

}  // namespace mm::sim
