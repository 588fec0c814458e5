#include "plots/map_raster.hpp"

#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/pointing.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mm::plots {

namespace {
constexpr double pi = std::numbers::pi;

int64_t nside_of(std::size_t npix) {
  const auto nside = static_cast<int64_t>(std::llround(std::sqrt(static_cast<double>(npix) / 12.0)));
  if (nside < 1 || 12 * nside * nside != static_cast<int64_t>(npix))
    throw std::invalid_argument("map plot: " + std::to_string(npix) + " values is not a HEALPix map size (12 nside²)");
  return nside;
}
}  // namespace

bool observed_value(double v, bool log_scale) {
  return std::isfinite(v) && v > -1e30 && (!log_scale || v > 0);
}

int64_t drawing_nside(int64_t map_nside, double cell_area_sr, double cells_per_pixel) {
  // Pixel area π / (3 nside²) ≥ cells_per_pixel × cell area.
  const double n = std::sqrt(pi / (3 * cells_per_pixel * cell_area_sr));
  return std::clamp<int64_t>(static_cast<int64_t>(std::floor(n)), 1, map_nside);
}

MapRaster rasterize(const std::vector<double>& map, const MapProjection& projection, bool log_scale) {
  const int64_t nside = nside_of(map.size());
  const Healpix_Base2 fine(nside, RING, SET_NSIDE);
  const int64_t nside_drawn = drawing_nside(nside, projection.cell_area_sr());

  // The map averaged onto nside_drawn: each observed pixel goes to the coarse
  // pixel that holds its centre; coarse pixels with no observed one stay unseen.
  // A cell whose own pixel is unobserved shows this average, so a sparse scan's
  // thin lines stay continuous while fully observed regions keep every pixel.
  std::vector<double> drawn;
  const Healpix_Base2 coarse(nside_drawn, RING, SET_NSIDE);
  if (nside_drawn < nside) {
    std::vector<double> sum(static_cast<std::size_t>(coarse.Npix()), 0.0);
    std::vector<int> count(sum.size(), 0);
    for (int64_t p = 0; p < fine.Npix(); ++p) {
      const double v = map[static_cast<std::size_t>(p)];
      if (!observed_value(v, log_scale)) continue;
      const auto q = static_cast<std::size_t>(coarse.ang2pix(fine.pix2ang(p)));
      sum[q] += v, ++count[q];
    }
    drawn.assign(sum.size(), healpix_unseen);
    for (std::size_t q = 0; q < sum.size(); ++q)
      if (count[q] > 0) drawn[q] = sum[q] / count[q];
  }

  MapRaster r;
  r.width = projection.width(), r.height = projection.height();
  r.nside_drawn = nside_drawn;
  r.value.assign(static_cast<std::size_t>(r.width) * r.height, NAN);
  r.kind.assign(r.value.size(), CellKind::outside);
  r.value_min = INFINITY, r.value_max = -INFINITY;
  for (int j = 0; j < r.height; ++j)
    for (int i = 0; i < r.width; ++i) {
      const auto dir = projection.cell_direction(i, j);
      if (!dir) continue;
      const auto c = static_cast<std::size_t>(j) * r.width + i;
      const pointing at(dir->theta, dir->phi);
      double v = map[static_cast<std::size_t>(fine.ang2pix(at))];
      if (!observed_value(v, log_scale) && !drawn.empty()) v = drawn[static_cast<std::size_t>(coarse.ang2pix(at))];
      if (!observed_value(v, log_scale)) {
        r.kind[c] = CellKind::unseen;
        continue;
      }
      r.kind[c] = CellKind::value;
      r.value[c] = static_cast<float>(v);
      r.value_min = std::min(r.value_min, v), r.value_max = std::max(r.value_max, v);
    }
  return r;
}

MapProjection choose_projection(const std::vector<double>& map, int width_cells, bool log_scale) {
  const int64_t nside = nside_of(map.size());
  const Healpix_Base2 hp(nside, RING, SET_NSIDE);
  double lon_lo = pi, lon_hi = -pi, lat_lo = pi, lat_hi = -pi;
  double mean_x = 0, mean_y = 0;  // circular mean of the observed longitudes: the Mollweide centre
  int64_t n_observed = 0;
  for (int64_t p = 0; p < hp.Npix(); ++p) {
    if (!observed_value(map[static_cast<std::size_t>(p)], log_scale)) continue;
    ++n_observed;
    const pointing a = hp.pix2ang(p);
    const double lon = a.phi > pi ? a.phi - 2 * pi : a.phi, lat = pi / 2 - a.theta;
    lon_lo = std::min(lon_lo, lon), lon_hi = std::max(lon_hi, lon);
    lat_lo = std::min(lat_lo, lat), lat_hi = std::max(lat_hi, lat);
    mean_x += std::cos(a.phi), mean_y += std::sin(a.phi);
  }
  if (lon_lo <= lon_hi && lon_hi - lon_lo < 2 * pi / 3 && lat_hi - lat_lo < 2 * pi / 3) {
    const double pad = 2 * std::sqrt(4 * pi / static_cast<double>(hp.Npix()));  // two pixels
    return MapProjection::lonlat_box(lon_lo - pad, lon_hi + pad, lat_lo - pad, lat_hi + pad, width_cells);
  }
  // Centred on 0° unless the observed longitudes lean one way (mean resultant
  // length above 0.2): a full sky is drawn as usual, a scan centred on itself.
  const bool leans = std::hypot(mean_x, mean_y) > 0.2 * static_cast<double>(n_observed);
  const double lon0 = leans ? std::atan2(mean_y, mean_x) : 0.0;
  return MapProjection::mollweide(lon0, width_cells);
}

}  // namespace mm::plots
