#include "plots/healpix_image.hpp"

#include <healpix_cxx/healpix_base.h>
#include <healpix_cxx/pointing.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "plots/gnuplot.hpp"

namespace mm::plots {

namespace {

constexpr double pi = std::numbers::pi;

bool observed(double v) { return std::isfinite(v) && v > -1e30; }

// Longitude in (−π, π].
double wrap(double phi) { return phi > pi ? phi - 2 * pi : phi; }

}  // namespace

void render_healpix_map(const std::vector<double>& map, const std::string& png_path, const MapImage& style) {
  const auto npix = static_cast<int64_t>(map.size());
  const int64_t nside = static_cast<int64_t>(std::llround(std::sqrt(static_cast<double>(npix) / 12.0)));
  if (12 * nside * nside != npix) throw std::invalid_argument("render_healpix_map: not a HEALPix map size");
  const Healpix_Base2 hp(nside, RING, SET_NSIDE);

  // Bounding box of the observed pixels.
  double lon_lo = pi, lon_hi = -pi, lat_lo = pi, lat_hi = -pi;
  double vmin = INFINITY, vmax = -INFINITY;
  double mean_x = 0, mean_y = 0;  // circular mean of the observed longitudes: the Mollweide centre
  for (int64_t p = 0; p < npix; ++p) {
    const double v = map[static_cast<std::size_t>(p)];
    if (!observed(v)) continue;
    const pointing a = hp.pix2ang(p);
    const double lon = wrap(a.phi), lat = pi / 2 - a.theta;
    lon_lo = std::min(lon_lo, lon), lon_hi = std::max(lon_hi, lon);
    lat_lo = std::min(lat_lo, lat), lat_hi = std::max(lat_hi, lat);
    mean_x += std::cos(a.phi), mean_y += std::sin(a.phi);
    if (!style.log_scale || v > 0) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  }
  const double lon0 = (mean_x == 0 && mean_y == 0) ? 0.0 : std::atan2(mean_y, mean_x);
  const bool patch = lon_hi - lon_lo < 2 * pi / 3 && lat_hi - lat_lo < 2 * pi / 3 && lon_lo <= lon_hi;
  const int w = style.width;
  int h = w / 2;
  double x0 = -2, x1 = 2, y0 = -1, y1 = 1;  // Mollweide plane
  if (patch) {
    const double pad = 2 * std::sqrt(4 * pi / static_cast<double>(npix));
    lon_lo -= pad, lon_hi += pad, lat_lo -= pad, lat_hi += pad;
    x0 = lon_lo, x1 = lon_hi, y0 = lat_lo, y1 = lat_hi;
    h = std::max(1, static_cast<int>(w * (lat_hi - lat_lo) / ((lon_hi - lon_lo) * std::cos(0.5 * (lat_lo + lat_hi)))));
  }

  // The raster, row by row from the bottom; NaN where nothing is observed.
  const std::filesystem::path png(png_path);
  const std::filesystem::path stem = png.parent_path() / png.stem();
  const std::string bin = stem.string() + ".bin";
  {
    std::ofstream out(bin, std::ios::binary);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const double x = x0 + (x1 - x0) * (i + 0.5) / w, y = y0 + (y1 - y0) * (j + 0.5) / h;
        double lon, lat, v = NAN;
        bool inside = true;
        if (patch) {
          lon = x, lat = y;
        } else {  // inverse Mollweide
          const double t = std::asin(std::clamp(y, -1.0, 1.0));
          lat = std::asin((2 * t + std::sin(2 * t)) / pi);
          lon = pi * x / (2 * std::cos(t));
          inside = std::abs(lon) <= pi;
        }
        if (inside) {
          // Mollweide: centred on the data, longitude growing to the left.
          double phi = patch ? lon : lon0 - lon;
          phi = std::fmod(phi + 4 * pi, 2 * pi);
          const double value = map[static_cast<std::size_t>(hp.ang2pix(pointing(pi / 2 - lat, phi)))];
          if (observed(value) && (!style.log_scale || value > 0)) v = value;
        }
        const float f = static_cast<float>(v);
        out.write(reinterpret_cast<const char*>(&f), sizeof f);
      }
  }
  const double deg = 180 / pi;
  std::ostringstream s;
  s << "set encoding utf8\nset terminal pngcairo size " << w + 200 << "," << h + 140 << " font 'Sans,11'\n"
    << "set output " << quote(png.filename().string()) << "\n"
    << "set title " << quote(style.title) << " noenhanced\n"
    << "set cblabel " << quote(style.units) << " noenhanced\n"
    << "set palette rgbformulae 33,13,10\nset size ratio -1\nunset key\n"
    << "set datafile missing NaN\n";
  if (style.log_scale) s << "set logscale cb\n";
  if (std::isfinite(vmin) && vmax > vmin) s << "set cbrange [" << vmin << ":" << vmax << "]\n";
  if (patch) {
    s << "set xlabel 'longitude (deg)'\nset ylabel 'latitude (deg)'\n"
      // Reversed x range: longitude grows to the left, as on the sky.
      << "set xrange [" << x1 * deg << ":" << x0 * deg << "]\nset yrange [" << y0 * deg << ":" << y1 * deg << "]\n"
      << "plot " << quote(stem.filename().string() + ".bin") << " binary array=(" << w << "," << h
      << ") format='%float' dx=" << (x1 - x0) * deg / w << " dy=" << (y1 - y0) * deg / h << " origin=(" << x0 * deg
      << "," << y0 * deg << ") with image\n";
  } else {
    s << "unset xtics\nunset ytics\nunset border\nset xrange [-2:2]\nset yrange [-1:1]\n"
      << "plot " << quote(stem.filename().string() + ".bin") << " binary array=(" << w << "," << h
      << ") format='%float' dx=" << 4.0 / w << " dy=" << 2.0 / h << " origin=(-2,-1) with image\n";
  }
  run_gnuplot(stem.string() + ".gp", s.str());
  std::filesystem::remove(bin);
}

}  // namespace mm::plots
