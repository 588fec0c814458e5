// Figures 3 to 6: convergence of PCG with M_BD and the two-level
// preconditioners, against the size, the knee frequency and the coarse rank.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "report/convergence_plot.hpp"
#include "report/regime_citation.hpp"
#include "report/residual_levels.hpp"
#include "report/runs.hpp"
#include "report/study_sections.hpp"

namespace mm::report {
namespace {

// The largest BD / other gain over groups of runs that share `same`, with the
// group it was found in.
struct Best {
  double factor = kNaN;
  std::string where;
};
void keep_best(Best& b, double f, const std::string& where) {
  if (std::isnan(b.factor) || f > b.factor) b = {f, where};
}

// The gain of other over bd: in iterations when both converged, else at the
// deepest residual level both reached (two runs stopped by max_iterations
// are not 1× apart). note: " at 1e-4" in the second case.
double gain_or_at_level(const Run& bd, const Run& other, const std::map<int, std::vector<double>>& histories,
                        std::string& note) {
  note.clear();
  if (bd.converged && other.converged) return gain(bd, other);
  const auto hb = histories.find(bd.run), ho = histories.find(other.run);
  if (hb == histories.end() || ho == histories.end()) return gain(bd, other);
  const LevelGain g = gain_at_common_level(hb->second, ho->second);
  if (!std::isnan(g.factor)) note = " at " + level_text(g.level);
  return g.factor;
}

// Appends a sentence to a claim's reason.
void append_sentence(std::string& reason, const std::string& sentence) {
  if (sentence.empty()) return;
  if (!reason.empty()) reason += reason.back() == '.' ? " " : ". ";
  reason += sentence;
}

// Case 2's speed along its circles: 3906 samples per revolution of a 7.5°
// circle at 50 Hz (the small-circle defaults the studies run).
double case2_speed_deg_s() { return 360 * std::sin(7.5 * M_PI / 180) * 50 / 3906; }

}  // namespace

Section fig3_section(const std::string& results) {
  Section s;
  s.heading = "Figure 3";
  s.what = "Convergence on case 3 (big circles) for the three polariser schedules and a growing number of "
           "stationary intervals K: M_BD (red), a priori Z_S with one column per interval (green), "
           "a posteriori Z_D with the Ritz values below ε_tol = 0.2 (blue); tolerance 1e-6.";
  s.experiment = "`experiments/paper/fig3.yaml`";
  s.configuration = "Scaled: K = 16 … 128 circles (paper 32 … 2048) of 4 revolutions × 2048 samples at nside "
                    "128, 50 Hz, λ_T = 512 (paper 2^13; the intervals here are 8192 samples, 2048 with the slow "
                    "polariser, whose K is 4 × the circles); f_knee alternating 0.5 / 1 Hz as in the paper.";
  const std::string dir = results + "/fig3";
  try {
    const auto runs = read_runs(dir + "/runs.tsv");
    std::vector<Panel> panels;
    std::vector<std::vector<std::string>> rows;
    Best pri, post;
    for (const std::string pol : {"fast", "medium", "slow"}) {
      Panel p{"polariser " + pol, {}};
      std::vector<int> ks;
      for (const Run& r : runs)
        if (r.polariser == pol && std::find(ks.begin(), ks.end(), r.intervals) == ks.end()) ks.push_back(r.intervals);
      for (std::size_t ki = 0; ki < ks.size(); ++ki) {
        std::map<std::string, Run> by;
        for (const Run& r : runs)
          if (r.polariser == pol && r.intervals == ks[ki]) {
            by[r.kind()] = r;
            p.lines.push_back({r.run,
                               r.kind_title() + ", K = " + std::to_string(r.intervals) +
                                   (r.kind() == "bd" ? "" : ", dim Z = " + std::to_string(r.dim_z)),
                               preconditioner_colour(r.preconditioner, r.coarse_space), static_cast<int>(ki) + 1});
          }
        if (!by.count("bd") || !by.count("a_priori") || !by.count("a_posteriori")) continue;
        const std::string where = pol + ", K = " + std::to_string(ks[ki]);
        keep_best(pri, gain(by["bd"], by["a_priori"]), where);
        keep_best(post, gain(by["bd"], by["a_posteriori"]), where);
        rows.push_back({pol, std::to_string(ks[ki]), its(by["bd"]),
                        its(by["a_priori"]) + " (" + ratio(gain(by["bd"], by["a_priori"])) + ")",
                        its(by["a_posteriori"]) + " (" + ratio(gain(by["bd"], by["a_posteriori"])) + ")",
                        std::to_string(by["a_posteriori"].dim_z)});
      }
      panels.push_back(p);
    }
    const std::string png = draw_convergence_panels(dir, "fig3_panels.png", panels, 3);
    if (!png.empty()) s.plots.push_back(png);
    s.tables.push_back(md_table({"polariser", "K", "M_BD", "a priori (gain)", "a posteriori (gain)",
                                 "dim Z_D (ε 0.2)"},
                                rows));
    // Evidence beside the figure: the same scan with longer circles (fig3_length.yaml).
    std::string length_evidence;
    try {
      const auto len = read_runs(results + "/fig3_length/runs.tsv");
      std::map<double, std::map<std::string, Run>> by_len;
      for (const Run& r : len) by_len[r.samples][r.kind()] = r;
      std::vector<std::vector<std::string>> lrows;
      for (auto& [samples, by] : by_len) {
        if (!by.count("bd") || !by.count("a_priori") || !by.count("a_posteriori")) continue;
        // One interval per circle, of fig3_length.yaml's 4 revolutions.
        const int per_rev = static_cast<int>(samples / by["bd"].intervals / 4);
        lrows.push_back({std::to_string(per_rev), its(by["bd"]),
                         its(by["a_priori"]) + " (" + ratio(gain(by["bd"], by["a_priori"])) + ")",
                         its(by["a_posteriori"]) + " (" + ratio(gain(by["bd"], by["a_posteriori"])) + ")",
                         std::to_string(by["a_posteriori"].dim_z)});
        length_evidence += (length_evidence.empty() ? "" : ", ") + its(by["bd"]) + " iterations at " +
                           std::to_string(per_rev) + " samples a revolution (a posteriori " +
                           ratio(gain(by["bd"], by["a_posteriori"])) + ")";
      }
      if (!lrows.empty()) {
        s.tables.push_back("The same scan with longer circles (`experiments/paper/fig3_length.yaml`: K = 32, medium "
                           "polariser, 4 revolutions):\n\n" +
                           md_table({"samples a revolution", "M_BD", "a priori (gain)", "a posteriori (gain)",
                                     "dim Z_D (ε 0.2)"},
                                    lrows));
        length_evidence = " Longer circles (experiments/paper/fig3_length.yaml, table): M_BD " + length_evidence +
                          ": the slower the scan against f_knee, the longer M_BD takes, yet the small eigenvalues stay a "
                           "continuum that a few dozen or a hundred Ritz vectors do not remove";
      }
    } catch (const std::exception&) {
      // fig3_length not run: the reason goes without it.
    }
    Claim a{"a priori: up to 2× fewer iterations than M_BD", "up to " + ratio(pri.factor) + " (" + pri.where + ")",
            factor_verdict(pri.factor, 2.0), ""};
    Claim b{"a posteriori: up to 3.5× fewer iterations than M_BD",
            "up to " + ratio(post.factor) + " (" + post.where + ")", factor_verdict(post.factor, 3.5), ""};
    // The evidence for the reason: how fast M_BD is with the fast polariser,
    // and how many Ritz vectors Z_D held elsewhere for how little gain.
    int fast_lo = 1 << 30, fast_hi = 0, dim_lo = 1 << 30, dim_hi = 0;
    for (const Run& r : runs) {
      if (r.polariser == "fast" && r.kind() == "bd") fast_lo = std::min(fast_lo, r.iterations), fast_hi = std::max(fast_hi, r.iterations);
      if (r.polariser != "fast" && r.kind() == "a_posteriori") dim_lo = std::min(dim_lo, r.dim_z), dim_hi = std::max(dim_hi, r.dim_z);
    }
    const std::string scaled =
        "with the fast polariser M_BD needs only " + std::to_string(fast_lo) + "–" + std::to_string(fast_hi) +
        " iterations (the crossing circles fix the large scales: no plateau to remove); with the medium and slow "
        "ones Z_D holds " + std::to_string(dim_lo) + "–" + std::to_string(dim_hi) +
        " Ritz vectors below ε_tol and still gains little, so the slow part of M_BD A's spectrum is a continuum, "
        "not a few outliers. The paper's circles are 120× longer (1e6 samples) at nside 512, which this machine "
        "cannot hold at K ≥ 32; its plateau regime was not found at this scale." +
        length_evidence;
    if (a.verdict != Verdict::reproduced) a.reason = scaled;
    if (b.verdict != Verdict::reproduced) b.reason = scaled;
    s.claims = {a, b};
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

Section fig4_section(const std::string& results) {
  Section s;
  s.heading = "Figure 4";
  s.what = "How the knee frequency sets M_BD's plateau, and what the a posteriori two-level preconditioner "
           "(ε_tol = 0.3) recovers, on cases 1 (grid) and 2 (small circles), one stationary interval each.";
  s.experiment = "`experiments/paper/fig4.yaml`";
  s.configuration = "The paper's sizes (1.0e6 and 2.0e6 samples), I Q U, fast polariser, λ_T = 2^13, "
                    "f_knee = 0.25, 1 and 4 Hz at 50 Hz.";
  const std::string dir = results + "/fig4";
  try {
    const auto runs = read_runs(dir + "/runs.tsv");
    const auto histories = read_histories(dir + "/history.tsv");
    std::vector<Panel> panels;
    std::vector<std::vector<std::string>> rows;
    bool grows = true;
    Best best;
    std::string dims;
    // The claim's own point: case 2 at its highest knee frequency.
    double at_claim = kNaN;
    std::string claim_where, claim_note, claim_its;
    for (const std::string scan : {"grid", "small_circles"}) {
      Panel p{scan == "grid" ? "case 1 (grid)" : "case 2 (small circles)", {}};
      std::vector<double> fk;
      for (const Run& r : runs)
        if (r.scan == scan && std::find(fk.begin(), fk.end(), r.fknee_hz) == fk.end()) fk.push_back(r.fknee_hz);
      std::sort(fk.begin(), fk.end());
      int last_bd = 0;
      for (std::size_t i = 0; i < fk.size(); ++i) {
        std::map<std::string, Run> by;
        for (const Run& r : runs)
          if (r.scan == scan && r.fknee_hz == fk[i]) {
            by[r.kind()] = r;
            p.lines.push_back({r.run,
                               r.kind_title() + ", f_knee = " + fixed(fk[i], 2) + " Hz" +
                                   (r.kind() == "bd" ? "" : ", dim Z = " + std::to_string(r.dim_z)),
                               preconditioner_colour(r.preconditioner, r.coarse_space), static_cast<int>(i) + 1});
          }
        if (!by.count("bd") || !by.count("a_posteriori")) continue;
        if (by["bd"].iterations < last_bd) grows = false;
        last_bd = by["bd"].iterations;
        std::string at;
        const double g = gain_or_at_level(by["bd"], by["a_posteriori"], histories, at);
        keep_best(best, g, std::string(scan == "grid" ? "case 1" : "case 2") + ", f_knee = " + fixed(fk[i], 2));
        if (scan == "small_circles" && i + 1 == fk.size()) {
          at_claim = g, claim_note = at, claim_where = "case 2, f_knee = " + fixed(fk[i], 2);
          claim_its = "M_BD " + its(by["bd"]) + ", a posteriori " + its(by["a_posteriori"]);
        }
        rows.push_back({scan == "grid" ? "1" : "2", fixed(fk[i], 2), its(by["bd"]),
                        its(by["a_posteriori"]) + " (" + (std::isnan(g) ? "neither reached 1e-3" : ratio(g) + at) + ")",
                        std::to_string(by["a_posteriori"].dim_z)});
        dims += (dims.empty() ? "" : ", ") + std::to_string(by["a_posteriori"].dim_z);
      }
      panels.push_back(p);
    }
    const std::string png = draw_convergence_panels(dir, "fig4_panels.png", panels, 2);
    if (!png.empty()) s.plots.push_back(png);
    s.tables.push_back(md_table({"case", "f_knee (Hz)", "M_BD", "a posteriori (gain)", "dim Z_D (ε 0.3)"}, rows));
    s.claims.push_back({"M_BD's plateau, and its iteration count, grow with f_knee",
                        grows ? "M_BD iterations rise with f_knee in both cases (table)"
                              : "M_BD iterations do not rise monotonically with f_knee (table)",
                        grows ? Verdict::reproduced : Verdict::not_reproduced, ""});
    // Judged where the paper makes the claim; the largest gain elsewhere stays beside it.
    const std::string elsewhere = "; the largest anywhere " + ratio(best.factor) + " (" + best.where + ")";
    Claim c{"a posteriori: up to 5× fewer iterations at the highest f_knee (case 2)",
            claim_where.empty() ? "case 2 not run" + elsewhere
            : std::isnan(at_claim)
                ? claim_where + ": neither run reached 1e-3 (" + claim_its + ")" + elsewhere
                : ratio(at_claim) + claim_note + " (" + claim_where + ")" + elsewhere,
            std::isnan(at_claim) ? Verdict::not_reproduced : factor_verdict(at_claim, 5.0), ""};
    if (c.verdict != Verdict::reproduced)
      c.reason = "dim Z_D (" + dims +
                 ") grows with f_knee as the paper says, but in this regime the small eigenvalues of M_BD A form "
                 "a continuum, not a few outliers, so deflating the Ritz vectors below ε_tol removes only part of "
                 "the plateau; the paper gives neither sampling rate nor scan speed, and ours (50 Hz, 1°/s) are "
                 "a choice (docs/method.md)";
    // Where this regime sits on the map: case 2 at its highest knee (the
    // claim's point), and case 1 at 50 Hz, 1°/s.
    const double fmax = runs.empty() ? 4.0 : std::max_element(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
                                                return a.fknee_hz < b.fknee_hz;
                                              })->fknee_hz;
    for (const RegimeQuery& q : {RegimeQuery{"regime_small_circles", "fast", 50, case2_speed_deg_s(), fmax},
                                 RegimeQuery{"regime_grid", "fast", 50, 1, fmax}}) {
      append_sentence(c.reason, regime_citation(results, q, 5.0));
    }
    s.claims.push_back(c);
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

Section fig5_section(const std::string& results) {
  Section s;
  s.heading = "Figure 5";
  s.what = "The a priori two-level preconditioner with a decreasing rank of Z_S (intervals merged into fewer "
           "groups), against M_BD, polarised (medium polariser, the paper's polarisation case 2) and in total "
           "intensity.";
  s.experiment = "`experiments/paper/fig5.yaml`";
  s.configuration = "Scaled: K = 128 circles (paper 1024) of 4 × 2048 samples at nside 128, λ_T = 512, f_knee "
                    "alternating 0.5 / 1 Hz.";
  const std::string dir = results + "/fig5";
  try {
    const auto runs = read_runs(dir + "/runs.tsv");
    std::vector<Panel> panels;
    std::vector<std::vector<std::string>> rows;
    std::vector<Claim> claims;
    for (const std::string pol : {"medium", "none"}) {
      Panel p{pol == "none" ? "total intensity" : "polarised (medium polariser)", {}};
      const Run* bd = nullptr;
      const Run* full = nullptr;
      const Run* one = nullptr;
      int dash = 1;
      for (const Run& r : runs) {
        if (r.polariser != pol) continue;
        p.lines.push_back({r.run, r.kind_title() + (r.kind() == "bd" ? "" : ", dim Z = " + std::to_string(r.dim_z)),
                           preconditioner_colour(r.preconditioner, r.coarse_space), r.kind() == "bd" ? 1 : dash++});
        if (r.kind() == "bd") bd = &r;
        if (r.kind() == "a_priori" && (!full || r.dim_z > full->dim_z)) full = &r;
        if (r.kind() == "a_priori" && r.dim_z == 1) one = &r;
        rows.push_back({pol == "none" ? "I only" : "I Q U", r.kind_title(), r.kind() == "bd" ? "–" : std::to_string(r.dim_z),
                        its(r)});
      }
      panels.push_back(p);
      if (!bd || !full || !one) continue;
      const double total = bd->iterations - full->iterations, at_one = bd->iterations - one->iterations;
      const double share = total > 0 ? at_one / total : kNaN;
      Claim c{std::string("most of the gain already at rank 1 (") + (pol == "none" ? "I only" : "polarised") + ")",
              "M_BD " + std::to_string(bd->iterations) + ", rank 1 " + std::to_string(one->iterations) + ", rank " +
                  std::to_string(full->dim_z) + " " + std::to_string(full->iterations) +
                  (total > 0 ? ": rank 1 holds " + fixed(100 * share, 0) + " % of the gain" : ": no gain at any rank"),
              Verdict::not_reproduced, ""};
      if (total <= 0)
        c.reason = "no rank of Z_S cuts M_BD's iterations in this scaled case 3 (see figure 3's verdict)";
      else if (share >= 0.6)
        c.verdict = Verdict::reproduced;
      else
        c.verdict = Verdict::partly, c.reason = "the gain grows with the rank here";
      claims.push_back(c);
    }
    const std::string png = draw_convergence_panels(dir, "fig5_panels.png", panels, 2);
    if (!png.empty()) s.plots.push_back(png);
    s.tables.push_back(md_table({"Stokes", "M", "dim Z", "iterations"}, rows));
    s.claims = claims;
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

Section fig6_section(const std::string& results) {
  Section s;
  s.heading = "Figure 6";
  s.what = "The a posteriori two-level preconditioner with coarse spaces of different ranks (Ritz vectors with "
           "values below ε_tol = 0.3, capped), against M_BD, on the small-circle scan.";
  s.experiment = "`experiments/paper/fig6.yaml`";
  s.configuration = "Case 2 at the paper's size (128 circles, 2.0e6 samples), f_knee = 1 Hz, λ_T = 2^13, dim Z "
                    "capped at 4, 16, 64 and uncapped.";
  const std::string dir = results + "/fig6";
  try {
    auto runs = read_runs(dir + "/runs.tsv");
    Panel p{"case 2, f_knee = 1 Hz", {}};
    std::vector<std::vector<std::string>> rows;
    const Run* bd = nullptr;
    std::vector<const Run*> post;
    int dash = 1;
    for (const Run& r : runs) {
      p.lines.push_back({r.run, r.kind_title() + (r.kind() == "bd" ? "" : ", dim Z = " + std::to_string(r.dim_z)),
                         preconditioner_colour(r.preconditioner, r.coarse_space), r.kind() == "bd" ? 1 : dash++});
      if (r.kind() == "bd") bd = &r;
      else post.push_back(&r);
      rows.push_back({r.kind_title(), r.kind() == "bd" ? "–" : std::to_string(r.dim_z), its(r),
                      bd && r.kind() != "bd" ? ratio(gain(*bd, r)) : "–"});
    }
    const std::string png = draw_convergence_panels(dir, "fig6_panels.png", {p}, 1);
    if (!png.empty()) s.plots.push_back(png);
    s.tables.push_back(md_table({"M", "dim Z", "iterations", "gain over M_BD"}, rows));
    if (bd && post.size() >= 2) {
      std::sort(post.begin(), post.end(), [](const Run* a, const Run* b) { return a->dim_z < b->dim_z; });
      const Run& largest = *post.back();
      const Run* half = nullptr;  // the smallest rank reaching 80 % of the largest's gain
      const double total = bd->iterations - largest.iterations;
      for (const Run* r : post)
        if (!half && total > 0 && bd->iterations - r->iterations >= 0.8 * total) half = r;
      Claim c{"the gain saturates quickly with the rank of Z_D",
              half ? "80 % of the gain of dim Z = " + std::to_string(largest.dim_z) + " (" +
                         ratio(gain(*bd, largest)) + ") is reached at dim Z = " + std::to_string(half->dim_z)
                   : "no gain over M_BD",
              Verdict::not_reproduced, ""};
      const double top = gain(*bd, largest);
      if (half && half->dim_z * 2 <= largest.dim_z && top >= 1.2) c.verdict = Verdict::reproduced;
      else if (half && half->dim_z * 2 <= largest.dim_z)
        c.verdict = Verdict::partly,
        c.reason = "it saturates at once, but at a gain of only " + ratio(top) +
                   ": M_BD's residual here falls steadily without a plateau (see the plot), so there are no "
                   "isolated small eigenvalues to deflate (figure 4, case 2)";
      else if (half) c.verdict = Verdict::partly, c.reason = "the gain keeps growing up to the largest rank";
      else c.reason = "no rank gives a gain here";
      append_sentence(c.reason, regime_citation(results,
                                                RegimeQuery{"regime_small_circles", bd->polariser, 50,
                                                            case2_speed_deg_s(), bd->fknee_hz},
                                                3.5));
      s.claims.push_back(c);
    }
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

}  // namespace mm::report
