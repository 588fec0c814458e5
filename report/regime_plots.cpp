#include "report/regime_plots.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "plots/gnuplot.hpp"
#include "report/regime_analysis.hpp"
#include "report/section.hpp"

namespace mm::report {
namespace {

const char* kFkneeColours[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#8c564b"};

struct Curve {
  std::string title;
  std::string colour;
  int dash = 1;
  std::vector<std::pair<double, double>> xy;
};

}  // namespace

std::string draw_regime_curves(const RegimeStudy& study, const std::string& x_variable, bool time,
                               const std::string& png_name) {
  if (!plots::gnuplot_available() || study.points.empty()) return "";
  std::vector<std::string> polarisers;
  std::vector<double> fknees;
  for (const auto& p : study.points) {
    if (std::find(polarisers.begin(), polarisers.end(), p.polariser) == polarisers.end())
      polarisers.push_back(p.polariser);
    if (std::find(fknees.begin(), fknees.end(), p.fknee_hz) == fknees.end()) fknees.push_back(p.fknee_hz);
  }
  std::sort(fknees.begin(), fknees.end());
  const auto [v0, n_v0] = modal(study.points, &RegimePoint::speed_deg_s);
  const auto [r0, n_r0] = modal(study.points, &RegimePoint::rate_hz);
  // With one (rate, speed) per point of a curve there are no series: the
  // points of a polariser and f_knee form one curve.
  const bool series = n_v0 > static_cast<int>(fknees.size() * polarisers.size());

  const std::filesystem::path dir(study.dir);
  const std::string stem = std::filesystem::path(png_name).stem().string();
  std::ofstream data(dir / (stem + ".tsv"));
  data << "# " << variable_title(x_variable) << "\t" << (time ? "time gain" : "iteration gain") << "\n";
  int block = 0;
  std::ostringstream s;
  const int rows = static_cast<int>(polarisers.size()), columns = static_cast<int>(kRegimeCoarseSpaces.size());
  s << "set encoding utf8\nset terminal pngcairo size " << 430 * columns << "," << 420 * rows + 60
    << " enhanced font 'Sans,9'\nset output " << plots::quote(png_name) << "\n"
    << "set logscale x\nset grid\nset key outside below horizontal maxcols 2 Left reverse noenhanced font ',8'\n"
    << "set xlabel " << plots::quote(variable_title(x_variable)) << " noenhanced\n"
    << "set ylabel " << plots::quote(time ? "time gain over M_BD (set-up included)" : "iteration gain over M_BD")
    << "\nset multiplot layout " << rows << "," << columns << " title "
    << plots::quote(study.name + ": " + (time ? "time" : "iteration") + " gain" +
                    (series ? "; solid: rate series at " + fixed(v0, 3) + "°/s, dashed: speed series at " +
                                  fixed(r0, 1) + " Hz"
                            : "; rate and speed change together"))
    << " noenhanced\n";
  for (const std::string& pol : polarisers)
    for (const std::string& coarse : kRegimeCoarseSpaces) {
      std::vector<Curve> curves;
      for (std::size_t f = 0; f < fknees.size(); ++f)
        for (int which = 0; which < (series ? 2 : 1); ++which) {
          Curve c;
          c.colour = kFkneeColours[f % 6];
          c.dash = which == 0 ? 1 : 2;
          c.title = "f_knee " + fixed(fknees[f], 2) + " Hz" + (series ? (which == 0 ? ", rate" : ", speed") : "");
          for (const auto& p : study.points) {
            if (p.polariser != pol || p.fknee_hz != fknees[f]) continue;
            if (series && (which == 0 ? p.speed_deg_s != v0 : p.rate_hz != r0)) continue;
            const double g = point_gain(p, coarse, time);
            if (g > 0) c.xy.push_back({variable_value(p, x_variable), g});
          }
          std::sort(c.xy.begin(), c.xy.end());
          if (!c.xy.empty()) curves.push_back(c);
        }
      s << "set title " << plots::quote(pol + " polariser, " + coarse_space_title(coarse)) << " noenhanced\nplot ";
      s << "1 with lines lc rgb '#999999' dt 3 notitle";
      for (const Curve& c : curves) {
        for (const auto& [x, y] : c.xy) data << x << "\t" << y << "\n";
        data << "\n\n";
        s << ", \\\n     " << plots::quote(stem + ".tsv") << " index " << block++
          << " using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 dt " << c.dash << " lc rgb " << plots::quote(c.colour)
          << " title " << plots::quote(c.title);
      }
      s << "\n";
    }
  s << "unset multiplot\n";
  data.close();
  try {
    plots::run_gnuplot((dir / (stem + ".gp")).string(), s.str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapmaker-report: warning: %s\n", e.what());
    return "";
  }
  return (dir / png_name).string();
}

}  // namespace mm::report
