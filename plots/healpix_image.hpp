#pragma once
// Renders a HEALPix map (RING ordering) as a PNG with gnuplot: the map is
// resampled onto a W × H raster, a Mollweide projection of the whole sky, or a
// longitude–latitude box around the observed pixels when they cover a patch
// (less than 120° either way), and drawn with `plot … with image`.
#include <string>
#include <vector>

namespace mm::plots {

struct MapImage {
  std::string title;
  std::string units;       // colour-bar label
  bool log_scale = false;  // logarithmic colour scale (hit maps)
  int width = 800;         // raster size; the PNG adds margins
};

// map: (12 nside²) values, RING ordering; unobserved pixels are NaN or
// HEALPix's undefined value (−1.6375e30), drawn blank. Writes png_path, plus the
// raster and script beside it (png_path without .png, + .bin / .gp).
void render_healpix_map(const std::vector<double>& map, const std::string& png_path, const MapImage& style);

}  // namespace mm::plots
