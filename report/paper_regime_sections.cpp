#include "report/paper_regime_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "plots/gnuplot.hpp"
#include "report/paper_size_study.hpp"
#include "report/residual_levels.hpp"

namespace mm::report {
namespace {

// The study's HEALPix resolution (scan_speed.yaml), for the pixel size in
// the governing variable: θ_pix = sqrt(4π / (12 nside²)).
constexpr int kScanSpeedNside = 512;

double pixel_deg(int nside) { return std::sqrt(4 * std::numbers::pi / (12.0 * nside * nside)) * 180 / std::numbers::pi; }

struct SpeedPoint {
  double speed = kNaN, rate = kNaN;
  const Run* bd = nullptr;
  const Run* priori = nullptr;
};

// Iterations and map error against speed, two panels; "" without gnuplot.
std::string draw_scan_speed(const std::string& dir, const std::vector<SpeedPoint>& points) {
  if (!plots::gnuplot_available()) return "";
  const std::string data = "scan_speed_points.tsv";
  {
    std::ofstream f(std::filesystem::path(dir) / data);
    f << "speed\tbd_iterations\ta_priori_iterations\tmap_err_i_uk\n";
    for (const auto& p : points)
      f << p.speed << '\t' << p.bd->iterations << '\t' << (p.priori ? std::to_string(p.priori->iterations) : "NaN")
        << '\t' << p.bd->map_err_i_uk << '\n';
  }
  const std::string png = "scan_speed_panels.png";
  const std::string script =
      "set encoding utf8\nset terminal pngcairo size 1100,450 font 'Sans,11'\nset output " + plots::quote(png) +
      "\nset datafile separator '\\t'\nset multiplot layout 1,2\nset logscale xy\nset grid\n"
      "set xlabel 'scan speed along the circle (°/s)'\nset key top right noenhanced\n"
      "set title 'Iterations to 1e-6'\nset ylabel 'iterations'\n"
      "plot " + plots::quote(data) + " skip 1 using 1:2 with linespoints lw 2 lc rgb '#d62728' title 'M_BD', '' skip 1 "
      "using 1:3 with linespoints lw 2 lc rgb '#2ca02c' title 'a priori'\n"
      "set title 'Map error, I'\nset ylabel 'µK rms'\n"
      "plot " + plots::quote(data) + " skip 1 using 1:4 with linespoints lw 2 lc rgb '#d62728' title 'M_BD solution'\n"
      "unset multiplot\n";
  try {
    plots::run_gnuplot((std::filesystem::path(dir) / "scan_speed_panels.gp").string(), script);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapmaker-report: warning: %s\n", e.what());
    return "";
  }
  return (std::filesystem::path(dir) / png).string();
}

}  // namespace

Section scan_speed_section(const std::string& results) {
  Section s;
  s.heading = "The scan speed";
  s.what = "The paper gives its circle length (10⁶ samples) and calls case 3 \"satellite-like\", but no sampling "
           "rate or scan speed; it says CMB map-making solves take \"of the order of O(100)\" iterations "
           "(appendix A). With the samples a revolution fixed, the speed along the circle sets how many pixels a "
           "knee period spans, and with it M_BD's plateau (docs/regime.md). This study fixes the paper-size "
           "profile's regime: the speed where M_BD needs O(100) iterations.";
  s.experiment = "`experiments/paper_size/scan_speed.yaml`";
  s.configuration = "The first 8 of 2048 consecutive big circles of 16 × 62,500 samples, nside 512, medium "
                    "polariser, f_knee 0.5 / 1 Hz, λ_T = 8192, tolerance 1e-6; the sampling rate is 62,500 × "
                    "speed / 180° (a 30° circle is 180° long).";
  s.no_claim = "no claim (the regime)";
  const auto st = read_study(results + "/scan_speed_paper_size");
  if (!st) {
    s.missing = "results/scan_speed_paper_size/ (`scripts/reproduce.sh --paper-size --only scan_speed`, about 10 "
                "minutes on 2 cores)";
    return s;
  }
  std::map<double, SpeedPoint> by_speed;
  for (const Run& r : st->runs) {
    SpeedPoint& p = by_speed[r.scan_speed_deg_s];
    p.speed = r.scan_speed_deg_s, p.rate = r.sample_rate_hz;
    if (r.kind() == "bd") p.bd = &r;
    if (r.kind() == "a_priori") p.priori = &r;
  }
  std::vector<SpeedPoint> points;
  std::vector<std::vector<std::string>> rows;
  const double pix = pixel_deg(kScanSpeedNside);
  double fknee_hi = 0;
  for (const Run& r : st->runs) fknee_hi = std::max(fknee_hi, std::stod(r.fknee.substr(r.fknee.rfind(',') + 1)));
  for (auto& [speed, p] : by_speed) {
    if (!p.bd || std::isnan(speed)) continue;
    points.push_back(p);
    rows.push_back({fixed(speed, 2), fixed(p.rate, 1), fixed(speed / (fknee_hi * pix), 2), its(*p.bd),
                    p.priori ? its(*p.priori) + " (" + ratio(gain(*p.bd, *p.priori)) + ")" : "–",
                    fixed(p.bd->map_err_i_uk, 2), fixed(p.bd->map_err_qu_uk, 2)});
  }
  if (points.empty()) {
    s.missing = "no M_BD run with a recorded scan speed in results/scan_speed_paper_size/runs.tsv";
    return s;
  }
  const std::string png = draw_scan_speed(st->dir, points);
  if (!png.empty()) s.plots.push_back(png);
  s.tables.push_back("Runs made at " + commits_text(st->runs) + ". Pixels per knee period = speed / (f_knee · θ_pix) "
                     "at the upper f_knee (" + fixed(fknee_hi, 1) + " Hz) and θ_pix = " + fixed(pix, 3) +
                     "° (nside " + std::to_string(kScanSpeedNside) + ").\n\n" +
                     md_table({"speed (°/s)", "rate (Hz)", "pixels per knee period", "M_BD iterations",
                               "a priori (gain)", "map error I (µK rms)", "map error Q, U (µK rms)"},
                              rows));
  // The profile's choice: the slowest speed at which M_BD needs at most a few hundred iterations.
  const SpeedPoint* chosen = nullptr;
  for (const auto& p : points)
    if (!chosen && p.bd->converged && p.bd->iterations <= 300) chosen = &p;
  std::string text;
  if (chosen)
    text = "M_BD needs " + std::to_string(chosen->bd->iterations) + " iterations at " + fixed(chosen->speed, 1) +
           "°/s and " + std::to_string(points.front().bd->iterations) + " at " + fixed(points.front().speed, 2) +
           "°/s; the map error falls from " + fixed(points.front().bd->map_err_i_uk, 1) + " to " +
           fixed(chosen->bd->map_err_i_uk, 1) + " µK. ";
  text += "The paper-size profile (`experiments/paper_size/`) runs at 3°/s, a revolution of a 30° circle a minute "
          "(Planck's spin of 1 rpm is 6°/s on its 85° circles). The earlier profile at 50 Hz, 0.144°/s "
          "(`experiments/paper_size_50hz/`, `scripts/reproduce.sh --paper-size-50hz`)";
  // Where 0.144°/s falls among the measured speeds.
  const SpeedPoint* below = nullptr;
  const SpeedPoint* above = nullptr;
  for (const auto& p : points) {
    if (p.speed <= 0.144) below = &p;
    if (p.speed > 0.144 && !above) above = &p;
  }
  auto point_text = [](const SpeedPoint& p) {
    return fixed(p.speed, 2) + "°/s (M_BD " + std::to_string(p.bd->iterations) + " iterations" +
           (p.priori ? ", a priori " + ratio(gain(*p.bd, *p.priori)) : std::string()) + ")";
  };
  if (below && above)
    text += " sits between " + point_text(*below) + " and " + point_text(*above) + ".";
  else
    text += " is outside the speeds measured here.";
  s.tables.push_back(text + "\n");
  return s;
}

Section method_differences_section() {
  Section s;
  s.heading = "Method differences";
  s.in_summary = false;
  s.what = "Where this suite's method, or the profile's choice of a parameter the paper leaves open, differs "
           "from the paper's (Szydlarski et al. 2014, sections 3–5); every verdict above and below is taken with "
           "these.";
  s.tables.push_back(md_table(
      {"what", "the paper", "here", "where it is said"},
      {{"two-level variant and start", "A-DEF1 (its eq. 2) from x₀ = 0",
        "A-DEF2 from the deflated start x₀ = Z E⁻¹ Zᵀ b, holding ‖Qᵀr‖/‖r‖ ≤ 1e-8 (restored when it drifts): "
        "A-DEF1 from zero stalls in finite precision on these problems",
        "[two_level.md](two_level.md#the-deflated-start), [in finite precision](two_level.md#in-finite-precision)"},
       {"coarse storage", "not stated", "float64 under A-DEF2 (float32 made some problems several times slower than M_BD)",
        "[two_level.md](two_level.md#in-finite-precision)"},
       {"a posteriori Z_D", "Ritz vectors of an earlier solve (appendix A)",
        "two routes, both reported: an Arnoldi run on a noise-only right-hand side of the same A (at most "
        "`krylov_steps` = 500 steps, ending earlier at the tolerance), and Rayleigh–Ritz on the Lanczos vectors "
        "of a prior M_BD PCG solve of that right-hand side to a third of the tolerance (`a_posteriori_cg`); "
        "`fig3_reuse.yaml` takes Z_D from one realisation's solve for the next, the paper's Monte-Carlo use",
        "[experiments.md](experiments.md#coarse-spaces), [two_level.md](two_level.md#a-single-right-hand-side)"},
       {"Ritz values kept", "below ε_tol", "every pair below ε_tol = 0.2, the ghosts of lost orthogonality dropped",
        "[experiments.md](experiments.md#coarse-spaces)"},
       {"iteration caps", "not stated", "1500 (fig3, fig3_slow, fig5, fig3_reuse), 1000 (fig3_k128), 100 for the "
        "scaling runs, which time iterations and take their counts from figure 3; the tables say how each run "
        "ended", "the YAML files"},
       {"slow polariser's f_knee", "alternates from one repetition of a circle to the next (section 5.1)",
        "the same (`noise.fknee_cycle: circle_and_repetition`) in the paper-size profile; the scaled profile "
        "alternates over the intervals", "[experiments.md](experiments.md#noise)"},
       {"scan speed", "not given (\"satellite-like\")", "3°/s along the circle (1041.7 Hz at 62,500 samples a "
        "revolution), chosen by the scan-speed study; 50 Hz, 0.144°/s in the earlier profile; the scaled profile "
        "scans at 50 Hz", "[the scan speed](#the-scan-speed)"},
       {"which K circles", "the first K of 2048 circles scanned one after another",
        "the same (`scan.circles.layout: consecutive`) in the paper-size profile; the scaled profile and the "
        "50 Hz one spread K circles over 180°", "[experiments.md](experiments.md#scancircles)"},
       {"K", "32 … 2048", "32 and 128 at the paper's size (this machine's memory and time); 16 … 128 scaled",
        "the figure sections"},
       {"verdict level", "iterations to 1e-6", "1e-6; where a run stops earlier, the deepest level both runs "
        "reached, said in the verdict and the summary", "each verdict"}}));
  return s;
}

Section which_preconditioner_section(const std::string& results) {
  Section s;
  s.heading = "Which preconditioner for my problem";
  s.in_summary = false;
  s.what = "For one solve, a preconditioner pays when its iterations saved outweigh its set-up; for a series of "
           "solves on the same A (Monte-Carlo noise realisations, `noise.realisations`), Z is built once and pays "
           "after the break-even count of solves. Measured on the paper-size problems of figure 3 (2 threads on "
           "this 2-core machine, with other work beside them).";
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, std::vector<double>> one_solve, breakeven;
  std::map<std::string, int> never;
  for (const char* dir : {"fig3_paper_size", "fig3_k128_paper_size", "fig3_slow_paper_size"}) {
    const auto st = read_study(results + "/" + dir);
    if (!st) continue;
    for (auto& [pol, by] : by_key_and_route(st->runs, true)) {
      if (!by.count("bd")) continue;
      const Run& bd = by["bd"];
      const std::string where = pol + ", K = " + std::to_string(bd.intervals);
      for (const std::string route : {"a_priori", "a_posteriori", "a_posteriori_cg"}) {
        if (!by.count(route)) continue;
        const Run& r = by[route];
        const double saved = bd.solve_s - r.solve_s;
        const double once = bd.solve_s / (r.solve_s + r.coarse_setup_s);
        const double n = saved > 0 ? std::ceil(r.coarse_setup_s / saved) : kNaN;
        one_solve[r.route_title()].push_back(once);
        if (std::isnan(n)) ++never[r.route_title()];
        else breakeven[r.route_title()].push_back(n);
        rows.push_back({where, r.route_title(), std::to_string(bd.iterations) + " / " + std::to_string(r.iterations),
                        fixed(bd.solve_s, 1) + " / " + fixed(r.solve_s, 1), fixed(r.coarse_setup_s, 1), ratio(once),
                        std::isnan(n) ? "never (no time saved a solve)" : fixed(n, 0)});
      }
    }
  }
  if (rows.empty()) {
    s.tables.push_back(std::string(kHowToRunPaperSize) + "\n");
    return s;
  }
  s.tables.push_back(md_table({"problem", "M", "iterations to 1e-6, M_BD / M", "solve (s), M_BD / M", "set-up (s)",
                               "one solve with set-up, gain over M_BD", "break-even solves"},
                              rows));
  // A median of counts: "8", or "4.5" between two.
  auto count = [](double n) { return fixed(n, n == std::floor(n) ? 0 : 1); };
  std::string advice;
  for (const auto& [title, gains] : one_solve) {
    const auto& b = breakeven[title];
    advice += "* **" + title + "**: one solve with its set-up " + ratio(median_of(gains)) + " M_BD's speed (median over " +
              std::to_string(gains.size()) + " problems, " + ratio(*std::min_element(gains.begin(), gains.end())) +
              "–" + ratio(*std::max_element(gains.begin(), gains.end())) + "); pays for its set-up after " +
              (b.empty() ? std::string("no number of solves") : count(median_of(b)) + " solves (median)") +
              (never[title] ? ", never on " + std::to_string(never[title]) + " problem(s) where it saves no time" : "") +
              ".\n";
  }
  s.tables.push_back(
      "In short:\n\n" + advice +
      "\nThe a priori Z_S costs dim Z A-products and needs stationary intervals with different noise (one column "
      "a circle or interval): of the three it is the one that can pay within a single solve. The a posteriori Z_D "
      "costs a prior solve or an Arnoldi run of a few hundred A-products: it pays in Monte-Carlo series on one "
      "scan, where it is built once. These times come from one run each on a shared machine (the per-iteration "
      "times of one problem's runs differ by up to 20 % for the same work, figure 10 has medians), so a "
      "break-even count is good to a factor of about 2. Keep "
      "M_BD where neither gains, as where the slow polariser's repetitions give repeated eigenvalues "
      "([two_level.md](two_level.md#repeated-eigenvalues)). Where the gains come from and how they move with the "
      "knee frequency, the scan speed and the geometry: [regime.md](regime.md#summary) and "
      "[two_level.md](two_level.md).\n");
  return s;
}

}  // namespace mm::report
