#include "plots/healpix_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "plots/gnuplot.hpp"
#include "plots/graticule.hpp"
#include "plots/map_projection.hpp"
#include "plots/map_raster.hpp"

namespace mm::plots {

std::string healpix_map_script(const MapRaster& r, const MapProjection& p, const MapImage& style,
                               const std::string& png_name, const std::string& raster_name) {
  const Palette palette = map_palette(style);
  const int w = r.width, h = r.height;
  std::ostringstream s;
  s << "set encoding utf8\nset terminal pngcairo size " << w + 240 << "," << h + 150
    << " font 'Sans,11' background '#ffffff'\n"
    << "set output " << quote(png_name) << "\n"
    << "set title " << quote(style.title) << " noenhanced\n"
    << "set cblabel " << quote(style.units) << " noenhanced\n"
    << palette_command(palette) << "unset key\n";
  double lo = r.value_min, hi = r.value_max;
  if (lo <= hi) {
    // A diverging palette centres on zero when the values straddle it.
    if (palette == Palette::diverging && lo < 0 && hi > 0) hi = std::max(-lo, hi), lo = -hi;
    if (hi == lo) lo -= style.log_scale ? 0.5 * lo : 1, hi += style.log_scale ? hi : 1;
    if (style.log_scale) s << "set logscale cb\n";
    const auto max_ticks = static_cast<std::size_t>(std::min(8, h / 40));  // 40 px of bar per label
    s << "set cbrange [" << lo << ":" << hi << "]\n" << cbtics_command(colourbar_ticks(lo, hi, style.log_scale, max_ticks));
  } else {
    s << "set cbrange [0:1]\nset label 'no observed pixels' at graph 0.5, graph 0.5 center front\n";
  }
  s << graticule_script(p);
  if (p.full_sky()) {
    s << "set size ratio -1\nunset xtics\nunset ytics\nunset border\nset lmargin 6\n"
      << "set xrange [-2.02:2.02]\nset yrange [-1.02:1.02]\n";
  } else {
    // Reversed x range: longitude grows to the left, as on the sky.
    s << "set size ratio " << static_cast<double>(h) / w << "\nset xlabel 'longitude'\nset ylabel 'latitude'\n"
      << "set xrange [" << p.x_hi() << ":" << p.x_lo() << "]\nset yrange [" << p.y_lo() << ":" << p.y_hi() << "]\n";
  }
  // Unobserved cells show the grey of the projection's area behind the
  // values, which are NaN (transparent) there: one object, where a grey
  // `with rgbalpha` layer of every cell took 2.4 of the 3.4 s a map PNG cost.
  char grey[8];
  std::snprintf(grey, sizeof grey, "#%02x%02x%02x", unseen_grey_level, unseen_grey_level, unseen_grey_level);
  if (p.full_sky())
    s << "set object 1 ellipse at 0,0 size 4,2 behind fillcolor rgb '" << grey << "' fillstyle solid 1.0 noborder\n";
  else
    s << "set object 1 rectangle from " << p.x_lo() << "," << p.y_lo() << " to " << p.x_hi() << "," << p.y_hi()
      << " behind fillcolor rgb '" << grey << "' fillstyle solid 1.0 noborder\n";
  std::ostringstream image;
  image << quote(raster_name) << " binary array=(" << w << "," << h << ") format='%float%float' dx="
        << (p.x_hi() - p.x_lo()) / w << " dy=" << (p.y_hi() - p.y_lo()) / h << " origin=(" << p.x_lo() << ","
        << p.y_lo() << ")";
  s << "plot " << image.str() << " using ($2 == 2 ? $1 : NaN) with image, \\\n     " << graticule_plot_clause << "\n";
  return s.str();
}

void render_healpix_map(const std::vector<double>& map, const std::string& png_path, const MapImage& style) {
  const MapProjection projection = choose_projection(map, style.width, style.log_scale);
  const MapRaster raster = rasterize(map, projection, style.log_scale);
  const std::filesystem::path png(png_path);
  const std::filesystem::path stem = png.parent_path() / png.stem();
  const std::string bin = stem.string() + ".bin";
  {
    std::ofstream out(bin, std::ios::binary);
    for (std::size_t c = 0; c < raster.value.size(); ++c) {
      const float cell[2] = {raster.value[c], static_cast<float>(static_cast<int>(raster.kind[c]))};
      out.write(reinterpret_cast<const char*>(cell), sizeof cell);
    }
    if (!out) throw std::runtime_error(bin + ": cannot write the map raster");
  }
  run_gnuplot(stem.string() + ".gp",
              healpix_map_script(raster, projection, style, png.filename().string(), stem.filename().string() + ".bin"));
  std::filesystem::remove(bin);
}

}  // namespace mm::plots
