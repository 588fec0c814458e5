#pragma once
// Where each raster cell of a map plot lies on the sky, and back: the
// Mollweide projection of the whole sky (equal area, centred on a chosen
// longitude, longitude growing to the left as seen from inside the sphere), or
// a longitude–latitude box around a patch (x scaled by cos of the central
// latitude so that shapes near its centre are kept).
#include <optional>

namespace mm::plots {

// A direction on the sky in radians: colatitude theta ∈ [0, π], longitude phi ∈ [0, 2π).
struct SkyDirection {
  double theta;
  double phi;
};

class MapProjection {
 public:
  // The whole sky, centred on longitude lon0_rad, width_cells × width_cells/2 cells.
  static MapProjection mollweide(double lon0_rad, int width_cells);
  // The box [lon_lo, lon_hi] × [lat_lo, lat_hi] (radians, lon_lo < lon_hi, may
  // be negative); the height in cells follows from the box's shape.
  static MapProjection lonlat_box(double lon_lo_rad, double lon_hi_rad, double lat_lo_rad, double lat_hi_rad,
                                  int width_cells);

  bool full_sky() const { return full_sky_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // The plane's extent: Mollweide x ∈ [−2, 2], y ∈ [−1, 1]; box: degrees of
  // longitude (x, drawn reversed) and latitude (y).
  double x_lo() const { return x_lo_; }
  double x_hi() const { return x_hi_; }
  double y_lo() const { return y_lo_; }
  double y_hi() const { return y_hi_; }

  // Inverse projection of cell (i, j)'s centre, i from the left of the plane's
  // x range, j from the bottom; nullopt outside the projection.
  std::optional<SkyDirection> cell_direction(int i, int j) const;
  // Inverse projection of a plane point (x, y).
  std::optional<SkyDirection> plane_to_sky(double x, double y) const;
  // Forward projection of (lon, lat) in radians to the plane (a box takes the
  // longitude in its own turn, x_lo ≤ x < x_lo + 360°).
  void sky_to_plane(double lon_rad, double lat_rad, double& x, double& y) const;
  // Sky area of one cell (steradians), at the box's centre for a box.
  double cell_area_sr() const;

 private:
  bool full_sky_ = true;
  int width_ = 0, height_ = 0;
  double lon0_ = 0;  // Mollweide's central longitude (radians)
  double x_lo_ = -2, x_hi_ = 2, y_lo_ = -1, y_hi_ = 1;
};

}  // namespace mm::plots
