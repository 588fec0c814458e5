#pragma once
// Case 1 of the paper: a square patch scanned along rows, then along columns,
// alternately, back and forth (boustrophedon). Defaults give the paper's table 1
// sizes: 8 passes × 128 lines × 977 samples = 1.0e6 samples, ≈ 7.8e3 pixels at
// nside 256.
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
  double sample_rate_hz = 200.0;   // samples per second
  double scan_speed_deg_s = 4.094; // speed along a line, degrees per second
};

// round(patch / (speed / rate)), at least 1.
std::size_t samples_per_line(const GridScanParams& p);
ScanSize grid_scan_size(const GridScanParams& p, Polariser polariser);
// One stationary interval covering the whole scan (paper case 1).
Scan grid_scan(const GridScanParams& p, Polariser polariser);

}  // namespace mm::sim
