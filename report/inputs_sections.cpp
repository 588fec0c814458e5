// Table 1, figures 1, 2 and 11: the problem sizes, the spectra and the inputs.
#include <cmath>
#include <filesystem>
#include <map>

#include "report/study_sections.hpp"
#include "report/tsv_reader.hpp"

namespace mm::report {
namespace fs = std::filesystem;

Section table1_section(const std::string& results) {
  Section s;
  s.heading = "Table 1";
  s.what = "The size of the three problems: observed pixels and samples.";
  s.experiment = "`experiments/paper/table1.yaml` (`mode: sizes`)";
  s.configuration = "Cases 1 and 2 at the paper's size; case 3 counted at full size (2048 circles, nside 512) "
                    "without allocating any TOD.";
  try {
    const Table t = Table::read(results + "/table1/table1.tsv");
    std::vector<std::vector<std::string>> rows;
    double worst = 0;
    for (std::size_t r = 0; r < t.size(); ++r) {
      const double ratio_px = t.number(r, "pixels") / t.number(r, "paper_pixels");
      worst = std::max(worst, std::abs(ratio_px - 1));
      rows.push_back({t.text(r, "case"), t.text(r, "scan"), t.text(r, "nside"), t.text(r, "pixels"),
                      t.text(r, "paper_pixels"), t.text(r, "samples"), t.text(r, "paper_samples")});
    }
    s.tables.push_back(md_table({"case", "scan", "nside", "pixels", "paper", "samples", "paper"}, rows));
    Claim c{"pixels and samples of table 1", "largest pixel-count difference " + fixed(100 * worst, 2) + " %",
            worst <= 0.01 ? Verdict::reproduced : Verdict::partly, ""};
    if (worst > 0.01)
      c.reason = "the paper does not give the scan geometry in full; the free parameters are in docs/scans.md";
    s.claims.push_back(c);
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

Section fig1_section(const std::string& results) {
  Section s;
  s.heading = "Figure 1";
  s.what = "The 20 smallest and largest eigenvalues (Ritz values of 300 Arnoldi steps) and the condition "
           "number of A, M_BD A and the two-level M A.";
  s.experiment = "`experiments/paper/fig1.yaml`";
  s.configuration = "Case 1 scaled to nside 128 (64 lines × 4 passes × 1000 samples), I Q U, λ_T = 1024; "
                    "the paper does not state its example's size.";
  try {
    const Table t = Table::read(results + "/fig1/runs.tsv");
    const Table sp = Table::read(results + "/fig1/spectrum.tsv");
    std::map<std::string, double> kappa, lmin;
    std::vector<std::vector<std::string>> rows;
    for (std::size_t r = 0; r < t.size(); ++r) {
      const std::string run = t.text(r, "run");
      double smallest = INFINITY;
      for (std::size_t q : sp.where("run", run))
        if (sp.text(q, "which") == "smallest") smallest = std::min(smallest, sp.number(q, "value"));
      const std::string key = t.text(r, "preconditioner") == "two_level" ? t.text(r, "coarse_space")
                                                                          : t.text(r, "preconditioner");
      kappa[key] = t.number(r, "kappa");
      lmin[key] = smallest;
      const std::map<std::string, std::string> names{
          {"none", "none (CG on A)"}, {"bd", "M_BD"}, {"a_priori", "a priori"}, {"a_posteriori", "a posteriori"}};
      rows.push_back({names.count(key) ? names.at(key) : key, t.text(r, "dim_z"), sci(smallest),
                      sci(t.number(r, "kappa")), t.text(r, "iterations")});
    }
    s.plots.push_back(results + "/fig1/spectrum.png");
    s.tables.push_back(md_table({"M", "dim Z", "smallest Ritz value", "κ", "PCG iterations"}, rows));
    const bool lifted = lmin["a_priori"] > lmin["bd"] && lmin["a_posteriori"] > lmin["bd"];
    const bool dropped = kappa["a_priori"] < kappa["bd"] && kappa["a_posteriori"] < kappa["bd"];
    s.claims.push_back({"two-level lifts the smallest eigenvalues of M_BD A",
                        "smallest: M_BD " + sci(lmin["bd"]) + ", a priori " + sci(lmin["a_priori"]) +
                            ", a posteriori " + sci(lmin["a_posteriori"]),
                        lifted ? Verdict::reproduced : Verdict::not_reproduced,
                        lifted ? "" : "see the table: a two-level smallest value is not above M_BD's"});
    s.claims.push_back({"κ drops", "κ: M_BD " + sci(kappa["bd"]) + ", a priori " + sci(kappa["a_priori"]) +
                                       ", a posteriori " + sci(kappa["a_posteriori"]),
                        dropped ? Verdict::reproduced : Verdict::not_reproduced, ""});
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

Section fig2_section(const std::string& results) {
  Section s;
  s.heading = "Figure 2";
  s.what = "The inputs: hit maps of the three scans, the first row of N⁻¹ for several knee frequencies, the "
           "CMB temperature map.";
  s.experiment = "`experiments/paper/fig2.yaml` (`mode: inputs`)";
  s.configuration = "Case 3 scaled to 64 circles at nside 256 (docs/scans.md); N⁻¹ rows for f_knee = 0.25, 1 "
                    "and 4 Hz at 50 Hz; sky at nside 512 with a 10′ beam.";
  const std::string d = results + "/fig2/";
  for (const char* f : {"run1_hits.png", "run2_hits.png", "run3_hits.png", "ninv_rows.png", "sky_i.png"})
    if (fs::exists(d + f)) s.plots.push_back(d + f);
  if (s.plots.empty()) s.missing = d + ": no figure-2 plots (has its study been run?)";
  return s;
}

Section fig11_section(const std::string& results) {
  Section s;
  s.heading = "Figure 11";
  s.what = "What the band limit λ_T and the Gaussian apodization do to the first row of N⁻¹ (right) and to the "
           "inverse noise spectrum that row implies (left).";
  s.experiment = "`experiments/paper/fig11.yaml` (`mode: noise_filter`)";
  s.configuration = "f_knee = 1 Hz at 50 Hz, λ_T = 10^4, 2000, 500, 100 (the paper's values), rows for an "
                    "interval of 1.0e6 samples.";
  try {
    const Table t = Table::read(results + "/fig11/noise_filter.tsv");
    s.plots.push_back(results + "/fig11/noise_filter.png");
    std::vector<std::vector<std::string>> rows;
    double lo = INFINITY, hi = 0;
    for (std::size_t r = 0; r < t.size(); ++r) {
      const bool apod = t.text(r, "apodize") == "true";
      const double q = t.number(r, "f_flat_over_f_defl");
      if (apod) lo = std::min(lo, q), hi = std::max(hi, q);
      rows.push_back({t.text(r, "lambda_t"), apod ? "yes" : "no", fixed(t.number(r, "f_defl_hz"), 5),
                      fixed(t.number(r, "f_flat_hz"), 5), fixed(q, 2)});
    }
    s.tables.push_back(md_table({"λ_T", "apodized", "f_defl = 1/(π λ_T t_samp), Hz",
                                 "f_flat (implied spectrum 2× off), Hz", "f_flat / f_defl"},
                                rows));
    const bool ok = lo >= 0.5 && hi <= 2;
    s.claims.push_back({"apodization flattens the inverse spectrum below f_defl = 1/(π λ_T t_samp)",
                        "apodized: f_flat / f_defl between " + fixed(lo, 2) + " and " + fixed(hi, 2),
                        ok ? Verdict::reproduced : Verdict::not_reproduced,
                        ok ? "" : "the flattening frequency is not within 2× of f_defl"});
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

}  // namespace mm::report
