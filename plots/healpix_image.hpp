#pragma once
// Renders a HEALPix map (RING ordering) as a PNG with gnuplot: Mollweide for
// the whole sky, or a longitude–latitude box around the observed pixels when
// they cover a patch (map_raster.hpp: choose_projection), with a graticule
// (graticule.hpp), a perceptual palette and several colour-bar ticks
// (map_colours.hpp). Unobserved pixels are grey, outside the projection is white.
#include <string>
#include <vector>

#include "plots/map_colours.hpp"

namespace mm::plots {

struct MapImage {
  std::string title;
  std::string units;       // colour-bar label, e.g. "μK" or "samples per pixel"
  bool log_scale = false;  // logarithmic colour scale (hit maps)
  int width = 800;         // raster size in cells; the PNG adds margins
};

// The palette a map is drawn with: sequential on a log scale (hits), diverging
// otherwise (temperature, Q, U, residuals).
inline Palette map_palette(const MapImage& style) { return style.log_scale ? Palette::sequential : Palette::diverging; }

// map: (12 nside²) values, RING ordering; unobserved pixels are NaN or
// HEALPix's undefined value (−1.6375e30), drawn grey. Writes png_path, plus
// the script beside it (png_path without .png, + .gp); the raster (.bin) it
// reads is removed once drawn.
void render_healpix_map(const std::vector<double>& map, const std::string& png_path, const MapImage& style);

// The gnuplot script render_healpix_map runs, for a raster written to
// raster_name (two floats per cell: value, kind 0 outside / 1 unseen / 2 value).
// Split out so that tests can read it without drawing.
struct MapRaster;
class MapProjection;
std::string healpix_map_script(const MapRaster& raster, const MapProjection& projection, const MapImage& style,
                               const std::string& png_name, const std::string& raster_name);

}  // namespace mm::plots
