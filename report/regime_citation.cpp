#include "report/regime_citation.hpp"

#include <cmath>
#include <filesystem>

#include "report/regime_analysis.hpp"
#include "report/regime_points.hpp"
#include "report/section.hpp"

namespace mm::report {

std::string regime_citation(const std::string& results, const RegimeQuery& q, double factor) {
  const std::string dir = results + "/" + q.study;
  // Without the map's results the verdict still points to where it was measured.
  if (!std::filesystem::exists(dir + "/runs.tsv"))
    return "Where this regime sits among its neighbours: the regime map, [regime.md](regime.md) (not cited with "
           "numbers here: its results, results/" + q.study + "/, were not in this report's results folder; "
           "`scripts/reproduce.sh --regime` makes them).";
  RegimeStudy st;
  try {
    st = read_regime_study(dir);
  } catch (const std::exception&) {
    return "";
  }
  const RegimePoint* near = nullptr;
  auto distance = [&](const RegimePoint& p) {
    return std::abs(std::log(p.fknee_hz / q.fknee_hz)) * 10 +  // the knee first, then the scan
           std::abs(std::log(p.rate_hz / q.rate_hz)) + std::abs(std::log(p.speed_deg_s / q.speed_deg_s));
  };
  double best = HUGE_VAL, top = 0;
  int on_scan = 0;
  for (const auto& p : st.points) {
    const double g = point_gain(p, q.coarse_space, false);
    if (!(g > 0)) continue;
    top = std::max(top, g), ++on_scan;
    if (p.polariser == q.polariser && distance(p) < best) best = distance(p), near = &p;
  }
  if (!near) return "";
  const auto reach = points_reaching(st.points, q.coarse_space, factor);
  const double g = point_gain(*near, q.coarse_space, false);
  const double g_time = point_gain(*near, q.coarse_space, true);
  // This study's own s and pixels per knee, scaled from the map's point (same θ_pix).
  const double here_s = near->samples_per_crossing * (q.rate_hz / near->rate_hz) * (near->speed_deg_s / q.speed_deg_s);
  const double here_knee = near->knee_pixels * (q.speed_deg_s / near->speed_deg_s) * (near->fknee_hz / q.fknee_hz);
  return "The regime map (docs/regime.md, " + st.name + ") at the nearest point, " + near->polariser + " polariser, " +
         fixed(near->rate_hz, 1) + " Hz at " + fixed(near->speed_deg_s, 2) + "°/s (s = " +
         fixed(near->samples_per_crossing, 1) + " samples per crossing, " + fixed(near->knee_pixels, 1) +
         " pixels per knee period; here " + fixed(here_s, 1) + " and " + fixed(here_knee, 1) +
         "), f_knee = " + fixed(near->fknee_hz, 2) + " Hz, gives " +
         coarse_space_title(q.coarse_space) + " " + ratio(g) + " in iterations and " + ratio(g_time) +
         " in time with its set-up; over the map's " + std::to_string(on_scan) + " points of this scan its largest gain is " +
         ratio(top) + ", and " + std::to_string(reach.size()) + " reach " + ratio(factor) + ".";
}

}  // namespace mm::report
