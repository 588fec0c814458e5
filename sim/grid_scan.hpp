#pragma once
// Case 1 of the paper: a square patch scanned along rows, then along columns,
// alternately, back and forth (boustrophedon). Defaults give the paper's table 1
// sizes: 8 passes × 128 lines × 1000 samples = 1.02e6 samples, 7762 pixels at
// nside 256. At 50 Hz and 1°/s a line takes 20 s, slow against f_knee = 1 Hz:
// the block-diagonal solver then needs a few hundred iterations with a plateau
// near 1e-3, the paper's regime (docs/method.md, "Scan speed and sampling").
#include <vector>

#include "sim/detector.hpp"
#include "sim/polariser.hpp"
#include "sim/scan.hpp"

namespace mm::sim {

struct GridScanParams {
  int nside = 256;                 // HEALPix resolution of the map
  double patch_deg = 20.0;         // side of the square patch, degrees
  double center_lon_deg = 0.0;     // patch centre, longitude, degrees
  double center_lat_deg = 0.0;     // patch centre, latitude, degrees
  int lines = 128;                 // lines per pass, evenly spaced across the patch
  int passes = 8;                  // passes; even passes run along rows, odd along columns
  double sample_rate_hz = 50.0;    // samples per second
  double scan_speed_deg_s = 1.0;    // speed along a line, degrees per second
};

// round(patch / (speed / rate)), at least 1.
std::size_t samples_per_line(const GridScanParams& p);
ScanSize grid_scan_size(const GridScanParams& p, Polariser polariser);
// One stationary interval covering the whole scan (paper case 1), as
// `detector` sees it (the boresight by default).
Scan grid_scan(const GridScanParams& p, Polariser polariser, const Detector& detector = {});
// The same samples streamed to a sink in blocks (scan.hpp) instead of held:
// returns the interval's offsets {0, n_samples}.
std::vector<std::size_t> grid_scan_blocks(const GridScanParams& p, Polariser polariser, const SampleSink& sink,
                                          const Detector& detector = {});

}  // namespace mm::sim
