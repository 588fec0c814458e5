#include "report/convergence_plot.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "plots/gnuplot.hpp"

namespace mm::report {

std::string preconditioner_colour(const std::string& preconditioner, const std::string& coarse_space) {
  if (preconditioner == "bd") return "#d62728";
  if (preconditioner == "none") return "#7f7f7f";
  if (coarse_space == "a_priori") return "#2ca02c";
  return "#1f77b4";
}

std::string draw_convergence_panels(const std::string& study_dir, const std::string& png_name,
                                    const std::vector<Panel>& panels, int columns) {
  if (!plots::gnuplot_available() || panels.empty()) return "";
  const int n = static_cast<int>(panels.size());
  const int rows = (n + columns - 1) / columns;
  std::size_t most = 0;
  for (const auto& p : panels) most = std::max(most, p.lines.size());
  std::ostringstream s;
  s << "set encoding utf8\nset terminal pngcairo size " << 620 * columns << ","
    << rows * (380 + 16 * static_cast<int>(most)) << " enhanced font 'Sans,10'\n"
    << "set output " << plots::quote(png_name) << "\n"
    << "set datafile separator '\\t'\nset logscale y\nset format y '10^{%T}'\nset grid\n"
    << "set xlabel 'iteration'\nset ylabel '‖b − A x_i‖ / ‖b‖'\n"
    << "set key outside below Left reverse noenhanced\n"
    << "set multiplot layout " << rows << "," << columns << "\n";
  for (const Panel& p : panels) {
    s << "set title " << plots::quote(p.title) << " noenhanced\nplot ";
    for (std::size_t k = 0; k < p.lines.size(); ++k) {
      const Line& l = p.lines[k];
      if (k) s << ", \\\n     ";
      s << "'history.tsv' skip 1 using 2:($1 == " << l.run << " ? $3 : NaN) with lines lw 2 dt " << l.dash
        << " lc rgb " << plots::quote(l.colour) << " title " << plots::quote(l.title);
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  const std::filesystem::path dir(study_dir);
  const std::string gp = (dir / png_name).replace_extension(".gp").string();
  // A plot that fails (e.g. a study whose histories are empty) leaves its
  // section with tables and claims, and says so, rather than losing them.
  try {
    plots::run_gnuplot(gp, s.str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapmaker-report: warning: %s\n", e.what());
    return "";
  }
  return (dir / png_name).string();
}

}  // namespace mm::report
