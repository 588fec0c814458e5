// Figure 7 and the map-quality side of appendix D: iterations and the solved
// map against the half bandwidth λ_T of N⁻¹.
#include <healpix_map.h>
#include <healpix_map_fitsio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "report/convergence_plot.hpp"
#include "report/runs.hpp"
#include "report/study_sections.hpp"

namespace mm::report {
namespace {

// RMS difference of two solved maps in μK over the pixels both solved, I
// with its mean difference removed (1/f noise leaves the monopole free),
// and Q, U together. NaN if a file is missing.
std::pair<double, double> map_distance_uk(const std::string& a_path, const std::string& b_path) {
  if (!std::filesystem::exists(a_path) || !std::filesystem::exists(b_path)) return {kNaN, kNaN};
  std::vector<Healpix_Map<double>> a(3), b(3);
  int cols = 0;
  for (int c = 0; c < 3; ++c) {
    try {
      read_Healpix_map_from_fits(a_path, a[static_cast<std::size_t>(c)], c + 1);
      read_Healpix_map_from_fits(b_path, b[static_cast<std::size_t>(c)], c + 1);
      ++cols;
    } catch (...) {
      break;  // an I-only map has one column
    }
  }
  // Unsolved pixels hold HEALPix's undefined value (experiments/io/fits_maps.hpp).
  auto seen = [](double v) { return v > 0.5 * Healpix_undef; };
  const int npix = a[0].Npix();
  double mean = 0;
  long n = 0;
  for (int p = 0; p < npix; ++p)
    if (seen(a[0][p]) && seen(b[0][p])) mean += a[0][p] - b[0][p], ++n;
  if (n == 0) return {kNaN, kNaN};
  mean /= static_cast<double>(n);
  double si = 0, squ = 0;
  for (int p = 0; p < npix; ++p) {
    if (!seen(a[0][p]) || !seen(b[0][p])) continue;
    si += std::pow(a[0][p] - b[0][p] - mean, 2);
    for (int c = 1; c < cols; ++c) squ += std::pow(a[static_cast<std::size_t>(c)][p] - b[static_cast<std::size_t>(c)][p], 2);
  }
  const double nn = static_cast<double>(n);
  return {1e6 * std::sqrt(si / nn), cols > 1 ? 1e6 * std::sqrt(squ / (2 * nn)) : kNaN};
}

}  // namespace

Section fig7_section(const std::string& results) {
  Section s;
  s.heading = "Figure 7";
  s.what = "Convergence against the half bandwidth λ_T of N⁻¹ with the three preconditioners, and the quality "
           "of the solved map against λ_T (the paper's appendix D): its error against the input sky, and its "
           "distance to the map solved with the widest band.";
  s.experiment = "`experiments/paper/fig7.yaml`";
  s.configuration = "Case 1 (grid, 1.0e6 samples in one interval), f_knee = 1 Hz at 50 Hz, λ_T = 2^10 … 2^19, "
                    "rows apodized (without apodization this noise's rows have decayed to 1e-8 of the diagonal "
                    "by lag 100, so λ_T ≥ 2^10 would change nothing: figure 11).";
  const std::string dir = results + "/fig7";
  try {
    const auto runs = read_runs(dir + "/runs.tsv");
    std::vector<int> lams;
    for (const Run& r : runs)
      if (std::find(lams.begin(), lams.end(), r.lambda_t) == lams.end()) lams.push_back(r.lambda_t);
    std::sort(lams.begin(), lams.end());
    std::map<std::pair<int, std::string>, Run> by;
    for (const Run& r : runs) by[{r.lambda_t, r.kind()}] = r;
    std::vector<Panel> panels;
    for (const std::string k : {"bd", "a_priori", "a_posteriori"}) {
      Panel p{k == "bd" ? "M_BD" : (k == "a_priori" ? "a priori" : "a posteriori"), {}};
      for (std::size_t i = 0; i < lams.size(); ++i)
        if (by.count({lams[i], k})) {
          const Run& r = by[{lams[i], k}];
          p.lines.push_back({r.run, "λ_T = 2^{" + std::to_string(static_cast<int>(std::log2(lams[i]))) + "}",
                             preconditioner_colour(r.preconditioner, r.coarse_space), static_cast<int>(i) + 1});
        }
      panels.push_back(p);
    }
    const std::string png = draw_convergence_panels(dir, "fig7_panels.png", panels, 3);
    if (!png.empty()) s.plots.push_back(png);

    const int widest = lams.back();
    std::vector<std::vector<std::string>> rows, quality;
    std::vector<double> dist;
    std::map<int, double> dist_at;
    for (int lam : lams) {
      auto cell = [&](const std::string& k) {
        if (!by.count({lam, k})) return std::string("–");
        const Run& r = by[{lam, k}];
        return k == "bd" || !by.count({lam, "bd"}) ? its(r) : its(r) + " (" + ratio(gain(by[{lam, "bd"}], r)) + ")";
      };
      rows.push_back({"2^" + std::to_string(static_cast<int>(std::log2(lam))), cell("bd"), cell("a_priori"),
                      cell("a_posteriori")});
      if (!by.count({lam, "bd"})) continue;
      const Run& r = by[{lam, "bd"}];
      const auto d = map_distance_uk(dir + "/run" + std::to_string(r.run) + "_map.fits",
                                     dir + "/run" + std::to_string(by[{widest, "bd"}].run) + "_map.fits");
      dist.push_back(d.first);
      dist_at[lam] = d.first;
      quality.push_back({"2^" + std::to_string(static_cast<int>(std::log2(lam))), fixed(r.map_err_i_uk, 3),
                         fixed(r.map_err_qu_uk, 3), fixed(d.first, 4), fixed(d.second, 4)});
    }
    s.tables.push_back(md_table({"λ_T", "M_BD", "a priori (gain)", "a posteriori (gain)"}, rows));
    s.tables.push_back("Map quality (M_BD solutions; the others agree with them to the solver's tolerance): RMS "
                       "over the solved pixels, in μK, I with its mean removed.\n\n" +
                       md_table({"λ_T", "error I vs sky", "error Q U vs sky", "I vs widest band",
                                 "Q U vs widest band"},
                                quality));
    auto at = [&](int lam, const std::string& k) { return by.count({lam, k}) ? &by[{lam, k}] : nullptr; };
    const Run *bd_lo = at(lams.front(), "bd"), *bd_hi = at(widest, "bd"), *post_hi = at(widest, "a_posteriori");
    const Run *bd_13 = at(8192, "bd"), *post_13 = at(8192, "a_posteriori");
    const double f1 = bd_lo && bd_hi ? gain(*bd_hi, *bd_lo) : kNaN;
    Claim c1{"M_BD: up to 10× fewer iterations when λ_T drops from 2^19 to 2^10",
             ratio(f1) + " (" + (bd_hi ? its(*bd_hi) : "–") + " → " + (bd_lo ? its(*bd_lo) : "–") + ")",
             factor_verdict(f1, 10), ""};
    const double f2 = bd_hi && post_hi ? gain(*bd_hi, *post_hi) : kNaN;
    Claim c2{"a posteriori: ~10× fewer iterations than M_BD at λ_T = 2^19", ratio(f2), factor_verdict(f2, 10), ""};
    const double f3 = bd_13 && post_13 ? gain(*bd_13, *post_13) : kNaN;
    Claim c3{"a posteriori: 2.5× fewer iterations than M_BD at λ_T = 2^13", ratio(f3), factor_verdict(f3, 2.5), ""};
    const std::string why =
        "with the apodized rows the band limit flattens the inverse spectrum below f_defl = 50/(π λ_T) Hz; at "
        "f_knee = 1 Hz the low-frequency weights that cause the plateau are already small at every λ_T swept, "
        "so λ_T moves the iteration count less than in the paper, whose sampling rate and scan speed are not "
        "given";
    for (Claim* c : {&c1, &c2, &c3})
      if (c->verdict != Verdict::reproduced) c->reason = why;
    bool falls = dist.size() >= 2;
    for (std::size_t i = 1; i < dist.size(); ++i)
      if (!(dist[i] <= dist[i - 1] * 1.05 || dist[i] < 1e-3)) falls = false;
    Claim c4{"a small λ_T costs map precision: the map approaches the widest-band one as λ_T grows",
             "distance to the widest-band map in I: " + (dist.empty() ? std::string("–") : fixed(dist.front(), 3)) +
                 " μK at 2^10, " + (dist_at.count(8192) ? fixed(dist_at[8192], 4) : std::string("–")) + " μK at 2^13",
             falls ? Verdict::reproduced : Verdict::not_reproduced,
             falls ? "" : "the distance does not fall steadily with λ_T (table)"};
    s.claims = {c1, c2, c3, c4};
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

}  // namespace mm::report
