#include "report/regime_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include "report/paper_size_study.hpp"
#include "report/regime_analysis.hpp"
#include "report/regime_plots.hpp"
#include "report/section.hpp"

namespace mm::report {
namespace {

struct StudyEntry {
  std::string folder;  // under results/
  std::string title;
  std::string yaml;
};

const std::vector<StudyEntry> kStudies = {
    {"regime_grid", "Grid (case 1's geometry)", "experiments/regime/grid.yaml"},
    {"regime_small_circles", "Small circles (case 2's geometry)", "experiments/regime/small_circles.yaml"},
    {"regime_big_circles", "Big circles at the paper's circle length (case 3)", "experiments/regime/big_circles.yaml"},
};

// The commits of the builds that made the map's runs (paper_size_study.hpp).
std::string regime_commits(const std::string& results) {
  std::vector<Run> all;
  for (const StudyEntry& e : kStudies) {
    const std::string path = results + "/" + e.folder + "/runs.tsv";
    if (!std::filesystem::exists(path)) continue;
    const auto runs = read_runs(path);
    all.insert(all.end(), runs.begin(), runs.end());
  }
  return commits_text(all);
}

// The paper's factors: a priori about 2×, a posteriori 3.5–5× (its figures 3–6).
double paper_factor(const std::string& coarse) { return coarse == "a_priori" ? 2.0 : 3.5; }

std::string range(const std::vector<const RegimePoint*>& pts, double RegimePoint::*field, int digits) {
  if (pts.empty()) return "–";
  double lo = pts.front()->*field, hi = lo;
  for (const auto* p : pts) lo = std::min(lo, p->*field), hi = std::max(hi, p->*field);
  return lo == hi ? fixed(lo, digits) : fixed(lo, digits) + "–" + fixed(hi, digits);
}

std::string polarisers_of(const std::vector<const RegimePoint*>& pts) {
  std::vector<std::string> out;
  for (const auto* p : pts)
    if (std::find(out.begin(), out.end(), p->polariser) == out.end()) out.push_back(p->polariser);
  std::string s;
  for (const auto& x : out) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "–" : s;
}

std::vector<std::string> polariser_list(const RegimeStudy& st) {
  std::vector<std::string> out;
  for (const auto& p : st.points)
    if (std::find(out.begin(), out.end(), p.polariser) == out.end()) out.push_back(p.polariser);
  return out;
}

// Median over the polarisers of the fraction of log(gain) a variable explains.
double median_explained(const RegimeStudy& st, const std::string& coarse, const std::string& variable) {
  std::vector<double> r2;
  for (const auto& pol : polariser_list(st)) {
    const double v = explained_fraction(st.points, pol, coarse, variable, false);
    if (!std::isnan(v)) r2.push_back(v);
  }
  return median(r2);
}

std::string best_point(const RegimeStudy& st, const std::string& coarse, bool time) {
  const RegimePoint* best = nullptr;
  for (const auto& p : st.points) {
    const double g = point_gain(p, coarse, time);
    if (g > 0 && (!best || g > point_gain(*best, coarse, time))) best = &p;
  }
  if (!best) return "–";
  return ratio(point_gain(*best, coarse, time)) + " (" + best->polariser + ", s " + fixed(best->samples_per_crossing, 1) +
         ", f_knee " + fixed(best->fknee_hz, 2) + ")";
}

std::string median_gain(const RegimeStudy& st, const std::string& coarse, bool time) {
  std::vector<double> g;
  for (const auto& p : st.points)
    if (point_gain(p, coarse, time) > 0) g.push_back(point_gain(p, coarse, time));
  if (g.empty()) return "–";
  return ratio(median_of(g));
}

int fell_back(const RegimeStudy& st, const std::string& coarse) {
  int n = 0;
  for (const auto& p : st.points) {
    const auto it = p.outcomes.find(coarse);
    if (it != p.outcomes.end() && coarse != "a_priori" && it->second.dim_z == 0) ++n;
  }
  return n;
}

// "1", "12", "never" (no time saved per solve).
std::string solves(double n) {
  if (std::isinf(n)) return "never";
  return std::to_string(std::max(1, static_cast<int>(std::ceil(n))));
}

// Median of the break-even counts, "never" counted as infinite.
std::string median_break_even(const RegimeStudy& st, const std::string& coarse) {
  std::vector<double> n;
  for (const auto& p : st.points) {
    const auto it = p.outcomes.find(coarse);
    if (it != p.outcomes.end() && !std::isnan(it->second.break_even_solves)) n.push_back(it->second.break_even_solves);
  }
  if (n.empty()) return "–";
  return solves(median_of(n));
}

std::string copy_plot(const std::string& png, const std::string& folder, const RegimeReportContext& ctx) {
  namespace fs = std::filesystem;
  if (png.empty() || !fs::exists(png)) return "";
  const std::string name = folder + "_" + fs::path(png).filename().string();
  fs::copy_file(png, fs::path(ctx.figures_dir) / name, fs::copy_options::overwrite_existing);
  return "![" + name + "](" + ctx.figures_rel + "/" + name + ")\n\n";
}

std::string points_table(const RegimeStudy& st) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : st.points) {
    std::vector<std::string> row = {p.polariser,        fixed(p.rate_hz, 1),           fixed(p.speed_deg_s, 3),
                                    fixed(p.fknee_hz, 2), fixed(p.samples_per_crossing, 1), fixed(p.knee_pixels, 1),
                                    fixed(p.samples, 0), std::to_string(p.bd_iterations) + (p.bd_converged ? "" : " (nc)")};
    for (const auto& coarse : kRegimeCoarseSpaces) {
      const auto it = p.outcomes.find(coarse);
      if (it == p.outcomes.end()) {
        row.push_back("–");
        continue;
      }
      const Outcome& o = it->second;
      std::string cell = std::isnan(o.iteration_gain)
                             ? "neither reached 1e-3"
                             : ratio(o.iteration_gain) + " / " + ratio(o.time_gain) + " / " + solves(o.break_even_solves);
      const bool at_tolerance = o.level > 1e-6 * 0.99 && o.level < 1e-6 * 1.01;
      cell += " (" + std::to_string(o.dim_z) + (o.level > 0 && !at_tolerance ? ", at " + sci(o.level) : "") + ")";
      if (coarse != "a_priori" && o.dim_z == 0) cell += " fell back";
      row.push_back(cell);
    }
    rows.push_back(row);
  }
  return md_table({"polariser", "rate (Hz)", "speed (°/s)", "f_knee (Hz)", "s", "pixels per knee", "samples",
                   "M_BD iterations", "a priori: iterations / time gain / break-even solves (dim Z)",
                   "a posteriori, Arnoldi", "a posteriori, first PCG"},
                  rows);
}

}  // namespace

std::string render_regime_report(const std::string& results, const RegimeReportContext& ctx) {
  std::filesystem::create_directories(ctx.figures_dir);
  std::ostringstream md;
  md << "# The regime map: where the two-level preconditioners gain\n\n"
        "<!-- Written by mapmaker-report --regime from results/regime_*/; do not edit by hand. -->\n\n"
        "The paper reports that the a priori two-level preconditioner needs about 2× fewer iterations than "
        "M_BD and the a posteriori one 3.5–5× fewer (its figures 3–6), but it gives neither the sampling rate "
        "nor the scan speed, and the gain depends on both. This map sweeps, on each of the paper's three scan "
        "types, the variables that could govern the gain, and records every point, including those where a "
        "preconditioner gains nothing or its coarse space is empty:\n\n"
        "* **samples per pixel crossing** s = θ_pix · rate / speed, the number of samples taken while the "
        "scan crosses one pixel of side θ_pix = √(4π / 12 nside²);\n"
        "* **pixels per knee period**, speed / (f_knee · θ_pix): how far the scan moves, in pixels, over the "
        "time the 1/f noise stays correlated;\n"
        "* **samples per knee period**, rate / f_knee, the knee in the time domain;\n"
        "* f_knee itself, and the polariser schedule.\n\n"
        "Only two of the first three are independent. The grid and small-circle studies reach the same s twice, "
        "once at a fixed speed by changing the rate (the *rate series*, solid curves) and once at a fixed rate "
        "by changing the speed (the *speed series*, dashed): at equal s the two series differ in the pixels "
        "and the samples per knee period. If s governs, the two series lie on each other.\n\n"
        "**How a gain is counted.** For each point, M_BD and each two-level run are compared at the deepest "
        "residual level of 1e-3 … 1e-6 that both reached (1e-6, the tolerance, when both converged): the "
        "iteration gain is M_BD's iterations to that level over the other's; the time gain is the same ratio "
        "of set-up + iterations × the measured time per iteration, where the set-up holds M_BD's blocks and, "
        "for the two-level preconditioners, Z, A Z, the coarse matrix E and, a posteriori, the prior solve "
        "that gives the Ritz vectors (an Arnoldi run of at most `solver.krylov_steps` = 500 steps, or a first "
        "PCG solve with M_BD, `a_posteriori_cg`). Simulation time is not counted. a posteriori keeps the Ritz "
        "vectors with values below ε_tol = 0.3; a point where none is below is recorded as *fell back* "
        "(dim Z = 0, the run is M_BD). The a priori coarse space has one column per stationary interval: the "
        "grid and the small circles are one interval, so their a priori Z is the single I monopole, as in the "
        "paper's cases 1 and 2.\n\n"
        "Reproduce with\n\n    "
     << ctx.command << "\n\nRuns made at " << regime_commits(results) << " (runs.tsv's commit column); drawn by the "
     << "report tool of commit `" << ctx.commit << "`; on " << ctx.machine << ", one thread per run (`solver.threads: 1`). Iteration counts are deterministic; times are not, and "
        "the time gains are only as steady as the machine was while the studies ran (the load column below).\n\n";
  if (!ctx.run_times.empty()) md << ctx.run_times << "\n";

  std::ostringstream summary, govern, pairs, sections;
  std::vector<std::vector<std::string>> summary_rows, govern_rows, pair_rows;
  for (const StudyEntry& e : kStudies) {
    const std::string dir = results + "/" + e.folder;
    sections << "## " << e.title << "\n\n`" << e.yaml << "`\n\n";
    RegimeStudy st;
    try {
      st = read_regime_study(dir);
    } catch (const std::exception& ex) {
      sections << "Not run yet (" << ex.what() << ").\n\n";
      continue;
    }
    sections << st.points.size() << " points (" << st.scan << ", nside " << st.nside << ", θ_pix = "
             << fixed(st.pixel_deg, 4) << "°), each solved with M_BD and the three two-level preconditioners.\n\n";
    const bool s_varies = [&] {
      for (const auto& p : st.points)
        if (std::abs(p.samples_per_crossing / st.points.front().samples_per_crossing - 1) > 0.01) return true;
      return false;
    }();
    if (s_varies) {
      sections << copy_plot(draw_regime_curves(st, "samples_per_crossing", false, "iterations_vs_s.png"),
                            e.folder, ctx);
      sections << copy_plot(draw_regime_curves(st, "knee_pixels", false, "iterations_vs_knee.png"), e.folder,
                            ctx);
      sections << copy_plot(draw_regime_curves(st, "samples_per_crossing", true, "time_vs_s.png"), e.folder,
                            ctx);
    } else {
      sections << "Every point has s = " << fixed(st.points.front().samples_per_crossing, 1)
               << ": the circle length is the paper's, and the rate and the speed change together.\n\n";
      sections << copy_plot(draw_regime_curves(st, "knee_pixels", false, "iterations_vs_knee.png"), e.folder,
                            ctx);
      sections << copy_plot(draw_regime_curves(st, "knee_pixels", true, "time_vs_knee.png"), e.folder, ctx);
    }
    sections << "Each two-level cell: iteration gain / time gain over M_BD for one solve, set-up included / "
                "the right-hand sides on the same A after which the set-up has paid for itself (dim Z; the "
                "residual level of the comparison when it is not 1e-6). *nc*: M_BD did not converge within "
                "`solver.max_iterations`.\n\n"
             << points_table(st) << "\n";

    for (const auto& coarse : kRegimeCoarseSpaces) {
      const auto reach = points_reaching(st.points, coarse, paper_factor(coarse));
      summary_rows.push_back({st.name, coarse_space_title(coarse), median_gain(st, coarse, false),
                              best_point(st, coarse, false), median_gain(st, coarse, true),
                              best_point(st, coarse, true), median_break_even(st, coarse),
                              std::to_string(reach.size()) + " of " + std::to_string(st.points.size()) + " (≥ " +
                                  ratio(paper_factor(coarse)) + ")",
                              reach.empty() ? "–"
                                            : "s " + range(reach, &RegimePoint::samples_per_crossing, 1) +
                                                  ", f_knee " + range(reach, &RegimePoint::fknee_hz, 2) + ", " +
                                                  polarisers_of(reach),
                              std::to_string(fell_back(st, coarse))});
      if (s_varies) {
        std::vector<std::string> row = {st.name, coarse_space_title(coarse)};
        std::string best;
        double best_r2 = -1;
        for (const auto& v : kRegimeVariables) {
          const double r2 = median_explained(st, coarse, v);
          row.push_back(fixed(r2, 2));
          if (r2 > best_r2) best_r2 = r2, best = v;
        }
        // Below 0.3 no single variable says much: the table shows it rather than a name.
        row.push_back(best_r2 >= 0.3 ? variable_title(best) : "none alone (R² < 0.3)");
        govern_rows.push_back(row);
        const EqualCrossingTest t = equal_crossing_test(st.points, coarse);
        pair_rows.push_back({st.name, coarse_space_title(coarse), std::to_string(t.pairs),
                             ratio(t.median_pair_ratio), ratio(t.median_along_s)});
      }
    }
  }
  md << "## Summary\n\n"
        "Iteration and time gains over M_BD, the median and the largest over each study's points; the time "
        "gain is for one solve with its own set-up, and the break-even count is the number of right-hand sides "
        "on the same A (a Monte-Carlo series, where Z is built once) after which the set-up has paid for "
        "itself. Then the points where the paper's factor (2× a priori, 3.5× a posteriori, in iterations) is "
        "reached, with their range.\n\n"
     << md_table({"study", "preconditioner", "median iteration gain", "largest (where)", "median time gain",
                  "largest time gain (where)", "median break-even solves", "points at the paper's factor", "where",
                  "fell back to M_BD"},
                 summary_rows)
     << "\n";
  if (!govern_rows.empty()) {
    md << "### Which variable governs the gain\n\n"
          "R² of a least-squares quadratic of log(iteration gain) in the log of each variable alone, per "
          "polariser, the median over the polarisers: 1 means that variable alone fixes the gain. f_knee has "
          "only three values, so its R² is the share of the spread between its three groups.\n\n"
       << md_table({"study", "preconditioner", "R², s", "R², pixels per knee", "R², samples per knee",
                    "R², f_knee", "explains most"},
                   govern_rows)
       << "\n"
          "The direct test: points at the same s (within 1 %), polariser and f_knee, reached once by the rate "
          "and once by the speed, against the change of the gain along s at the fixed speed. A variable that "
          "governs leaves the first ratio near 1× while the second is large.\n\n"
       << md_table({"study", "preconditioner", "pairs at equal s", "median ratio of their gains",
                    "median ratio along s (rate series)"},
                   pair_rows)
       << "\n";
  }
  md << sections.str();
  return md.str();
}

}  // namespace mm::report
