#include "plots/map_projection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mm::plots {

namespace {
constexpr double pi = std::numbers::pi;
constexpr double deg = 180 / pi;
double wrap_2pi(double phi) { return std::fmod(std::fmod(phi, 2 * pi) + 2 * pi, 2 * pi); }
}  // namespace

MapProjection MapProjection::mollweide(double lon0_rad, int width_cells) {
  MapProjection p;
  p.full_sky_ = true;
  p.width_ = std::max(2, width_cells);
  p.height_ = p.width_ / 2;
  p.lon0_ = lon0_rad;
  return p;
}

MapProjection MapProjection::lonlat_box(double lon_lo, double lon_hi, double lat_lo, double lat_hi, int width_cells) {
  MapProjection p;
  p.full_sky_ = false;
  p.width_ = std::max(2, width_cells);
  lat_lo = std::max(lat_lo, -pi / 2), lat_hi = std::min(lat_hi, pi / 2);
  const double c = std::max(0.05, std::cos(0.5 * (lat_lo + lat_hi)));
  p.height_ = std::max(1, static_cast<int>(std::lround(p.width_ * (lat_hi - lat_lo) / ((lon_hi - lon_lo) * c))));
  p.x_lo_ = lon_lo * deg, p.x_hi_ = lon_hi * deg, p.y_lo_ = lat_lo * deg, p.y_hi_ = lat_hi * deg;
  return p;
}

std::optional<SkyDirection> MapProjection::cell_direction(int i, int j) const {
  return plane_to_sky(x_lo_ + (x_hi_ - x_lo_) * (i + 0.5) / width_, y_lo_ + (y_hi_ - y_lo_) * (j + 0.5) / height_);
}

std::optional<SkyDirection> MapProjection::plane_to_sky(double x, double y) const {
  if (!full_sky_) return SkyDirection{pi / 2 - y / deg, wrap_2pi(x / deg)};
  // Inverse Mollweide: y = sin t, x = (2/π) λ cos t, sin φ = (2t + sin 2t)/π.
  if (std::abs(y) > 1) return std::nullopt;
  const double t = std::asin(y);
  const double lat = std::asin(std::clamp((2 * t + std::sin(2 * t)) / pi, -1.0, 1.0));
  const double c = std::cos(t);
  const double lon = c > 0 ? pi * x / (2 * c) : 0.0;
  if (std::abs(lon) > pi) return std::nullopt;
  return SkyDirection{pi / 2 - lat, wrap_2pi(lon0_ - lon)};  // longitude grows to the left
}

void MapProjection::sky_to_plane(double lon, double lat, double& x, double& y) const {
  if (!full_sky_) {
    x = lon * deg, y = lat * deg;
    while (x < x_lo_) x += 360;  // the box's own turn of longitude
    while (x >= x_lo_ + 360) x -= 360;
    return;
  }
  // Auxiliary angle t of 2t + sin 2t = π sin φ, by Newton (converges in a few steps away from the poles).
  double rel = std::remainder(lon0_ - lon, 2 * pi);
  if (rel == pi) rel = -pi;  // keep −π on the left edge
  double t = lat;
  if (std::abs(lat) < pi / 2 - 1e-9)
    for (int k = 0; k < 50; ++k) {
      const double f = 2 * t + std::sin(2 * t) - pi * std::sin(lat);
      const double step = f / (2 + 2 * std::cos(2 * t));
      t -= step;
      if (std::abs(step) < 1e-12) break;
    }
  x = 2 * rel * std::cos(t) / pi;
  y = std::sin(t);
}

double MapProjection::cell_area_sr() const {
  const double dx = (x_hi_ - x_lo_) / width_, dy = (y_hi_ - y_lo_) / height_;
  if (full_sky_) return dx * dy * 2;  // the ellipse's plane area 2π holds 4π sr
  return dx / deg * dy / deg * std::cos(0.5 * (y_lo_ + y_hi_) / deg);
}

}  // namespace mm::plots
