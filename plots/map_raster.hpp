#pragma once
// A HEALPix map resampled onto a map projection's cells: each cell takes the
// value of the pixel that contains its centre on the sky (ang2pix of the
// inverse projection), so pixels are drawn as filled areas. Where pixels are
// smaller than cells, a cell whose own pixel is unobserved shows instead the
// average of the observed pixels in the coarser pixel (spanning about two
// cells) that holds it, so that features a pixel wide (a scan's circles) stay
// continuous instead of being hit or missed cell by cell.
#include <cstdint>
#include <vector>

#include "plots/map_projection.hpp"

namespace mm::plots {

// What a raster cell shows.
enum class CellKind : std::uint8_t {
  outside,  // beyond the projection's edge: left transparent
  unseen,   // inside, on an unobserved pixel (NaN, UNSEEN, or ≤ 0 on a log scale): grey
  value,    // inside, on an observed pixel
};

struct MapRaster {
  int width = 0, height = 0;
  std::vector<float> value;     // (height × width), rows from the bottom; NaN unless kind is value
  std::vector<CellKind> kind;   // (height × width)
  int64_t nside_drawn = 0;      // nside of the coarse map unobserved cells fall back to (the map's: none)
  double value_min = 0, value_max = 0;  // range of the values drawn; min > max when none
};

// HEALPix's undefined value (healpy's UNSEEN).
inline constexpr double healpix_unseen = -1.6375e30;

// Whether v is an observed value: finite, not UNSEEN, and > 0 when log_scale.
bool observed_value(double v, bool log_scale);

// The largest nside ≤ map_nside whose pixels cover at least `cells_per_pixel`
// cells of area cell_area_sr: the coarse map's.
int64_t drawing_nside(int64_t map_nside, double cell_area_sr, double cells_per_pixel = 4);

// map: (12 nside²) values, RING ordering. Throws std::invalid_argument on a size that is not 12 nside².
MapRaster rasterize(const std::vector<double>& map, const MapProjection& projection, bool log_scale);

// The projection a map is drawn in: a longitude–latitude box around the
// observed pixels when they span less than 120° either way, else Mollweide
// centred on their circular mean longitude (on 0° when they spread all round).
MapProjection choose_projection(const std::vector<double>& map, int width_cells, bool log_scale);

}  // namespace mm::plots
