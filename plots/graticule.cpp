#include "plots/graticule.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace mm::plots {

namespace {
constexpr double pi = std::numbers::pi;
constexpr double rad = pi / 180;

// "30°", "−60°", "0°".
std::string degrees(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g°", std::abs(v) < 1e-9 ? 0.0 : v);
  return b;
}

void mollweide(const MapProjection& p, std::ostringstream& data, std::ostringstream& labels) {
  double x = 0, y = 0;
  // Parallels are straight lines in Mollweide; the equator is left to the meridian labels.
  for (int lat = -60; lat <= 60; lat += 30) {
    p.sky_to_plane(0, lat * rad, x, y);  // only y matters
    const double half = 2 * std::sqrt(1 - y * y);
    data << -half << ' ' << y << '\n' << half << ' ' << y << "\n\n";
    if (lat != 0)
      labels << "set label " << "'" << degrees(lat) << "' at " << -half - 0.03 << ',' << y
             << " right font ',9' tc rgb '#404040' front\n";
  }
  // Meridians every 30° of true longitude, wherever the centre falls; the one on the edge is the outline.
  for (int lon = -150; lon <= 180; lon += 30) {
    p.sky_to_plane(lon * rad, 0, x, y);
    if (std::abs(std::abs(x) - 2) < 1e-6) continue;
    for (int k = -90; k <= 90; ++k) {
      double mx = 0, my = 0;
      p.sky_to_plane(lon * rad, k * rad, mx, my);
      data << mx << ' ' << my << '\n';
    }
    data << '\n';
    labels << "set label '" << degrees(lon) << "' at " << x << ",-0.035 center font ',9' tc rgb '#303030' boxed front\n";
  }
  // The outline: x = ±2 √(1 − y²).
  for (int k = 0; k <= 360; ++k) {
    const double t = k * rad;
    data << 2 * std::cos(t) << ' ' << std::sin(t) << '\n';
  }
  data << '\n';
}
}  // namespace

double graticule_step_deg(double span_deg) {
  for (double s : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0})
    if (span_deg / s <= 8) return s;
  return 30;
}

std::string graticule_script(const MapProjection& p) {
  std::ostringstream data, labels;
  if (p.full_sky()) {
    mollweide(p, data, labels);
  } else {
    // A patch's graticule is the axes' grid; the datablock stays empty apart
    // from a point off the plot, so that the caller's plot clause is the same.
    const double sx = graticule_step_deg(p.x_hi() - p.x_lo()), sy = graticule_step_deg(p.y_hi() - p.y_lo());
    labels << "set xtics " << sx << " format '%g°' out nomirror\nset ytics " << sy << " format '%g°' out nomirror\n"
           << "set grid xtics ytics front lt 1 lc rgb '#404040' lw 0.8 dt solid\n";
    data << "NaN NaN\n";
  }
  // Labels on the map sit on a translucent white box, readable over any colour.
  return "$graticule << EOD\n" + data.str() + "EOD\n" + "set style textbox opaque fc rgb '#60ffffff' noborder\n" +
         labels.str();
}

}  // namespace mm::plots
