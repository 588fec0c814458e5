// Figure 3 at the paper's size: experiments/paper_size/fig3.yaml (K = 32,
// medium and fast), fig3_k128.yaml (K = 128, medium), fig3_slow.yaml (K = 32
// intervals) and fig3_reuse.yaml (Z_D from a solved realisation, applied to
// the next), and fig3_krylov.yaml where a profile has it.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "report/paper_size_sections.hpp"
#include "report/paper_size_study.hpp"
#include "report/residual_levels.hpp"

namespace mm::report {
namespace {

// The best gain of a kind of preconditioner over M_BD, and where it was.
struct Best {
  double factor = kNaN, level = 0, speed = kNaN;
  std::string where;
  void offer(const LevelGain& g, const std::string& at, double speed_deg_s) {
    if (std::isnan(g.factor) || (!std::isnan(factor) && g.factor <= factor)) return;
    factor = g.factor, level = g.level, where = at, speed = speed_deg_s;
  }
  // Where the verdict was taken: "paper size, 3°/s, fast, K = 32, at 1e-6".
  std::string basis() const {
    if (std::isnan(factor)) return "";
    return "paper size, " + (std::isnan(speed) ? std::string() : fixed(speed, speed < 1 ? 3 : 1) + "°/s, ") + where +
           ", at " + level_text(level);
  }
};

const Run* second_solve(const Study& st, const std::string& route) {
  for (const Run& r : st.runs)
    if (r.route() == route && r.label.size() >= 4 && r.label.compare(r.label.size() - 4, 4, " r=1") == 0) return &r;
  return nullptr;
}

// fig3_reuse.yaml: Z_D from the first solve's Lanczos vectors against M_BD,
// both on the second right-hand side ("… r=1"): a sentence, and the gain
// offered to the a posteriori claim; "" without the study.
std::string reuse_evidence(const std::string& results, Best& post, std::vector<std::string>& post_text) {
  const auto st = read_study(results + "/fig3_reuse_paper_size");
  if (!st) return "";
  const Run* bd = second_solve(*st, "bd");
  const Run* reused = second_solve(*st, "a_posteriori_cg");
  if (!bd || !reused) return "";
  const LevelGain g = gain_at_common_level(st->history(*bd), st->history(*reused));
  const std::string where = bd->polariser + ", K = " + std::to_string(bd->intervals) + ", Monte-Carlo reuse";
  post.offer(g, where, bd->scan_speed_deg_s);
  post_text.push_back(where + ": " + gain_text(g));
  auto last = [&](const Run& r) { return sci(st->history(r).empty() ? kNaN : st->history(r).back()); };
  return "Z_D from the first realisation's solve (M_BD, its Lanczos vectors), applied to the second "
         "(`fig3_reuse.yaml`, " + where + "): dim Z = " + std::to_string(reused->dim_z) + ", " + gain_text(g) +
         " over M_BD on the same right-hand side; residual at the end: M_BD " + last(*bd) + " after " +
         std::to_string(bd->iterations) + " iterations, reused Z_D " + last(*reused) + " after " +
         std::to_string(reused->iterations) + "; " + ritz_text(*reused);
}

// fig3_krylov.yaml (the 50 Hz profile): Z_D from noise-only Arnoldi runs of
// several lengths and ε_tol against M_BD on the same problem; "" without it.
std::string krylov_evidence(const std::string& results, const std::string& suffix) {
  const auto st = read_study(results + "/fig3_krylov" + suffix);
  if (!st) return "";
  const Run* bd = nullptr;
  for (const Run& r : st->runs)
    if (r.kind() == "bd") bd = &r;
  if (!bd) return "";
  std::string parts;
  for (const Run& r : st->runs) {
    if (r.kind() != "a_posteriori") continue;
    parts += std::string(parts.empty() ? "" : "; ") + fixed(r.setup_a_products, 0) + " steps at ε_tol " +
             fixed(r.eps_tol, 2) + ": dim Z " + std::to_string(r.dim_z) + ", " +
             gain_text(gain_at_common_level(st->history(*bd), st->history(r))) + ", set-up " +
             fixed(r.coarse_setup_s, 0) + " s, smallest Ritz value " +
             (r.ritz_values.empty() ? std::string("–") : r.ritz_values.substr(0, r.ritz_values.find(',')));
  }
  if (parts.empty()) return "";
  return "Arnoldi runs of other lengths or ε_tol (`fig3_krylov.yaml`, K = " + std::to_string(bd->intervals) +
         ", gains over M_BD): " + parts;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : "; ") + x;
  return out;
}

// The a posteriori routes a study may hold, in table order.
const char* const kRoutes[] = {"bd", "a_priori", "a_posteriori", "a_posteriori_cg"};

}  // namespace

void add_fig3_paper_size(Section& s, const std::string& results) {
  const std::vector<std::pair<std::string, std::string>> files{
      {"fig3_paper_size", "fig3.yaml"}, {"fig3_k128_paper_size", "fig3_k128.yaml"},
      {"fig3_slow_paper_size", "fig3_slow.yaml"}};
  std::vector<std::pair<Study, std::string>> studies;
  for (const auto& [dir, file] : files)
    if (auto st = read_study(results + "/" + dir)) studies.emplace_back(std::move(*st), file);
  if (studies.empty()) {
    s.tables.push_back(std::string(kHowToRunPaperSize) + "\n");
    return;
  }
  s.experiment += "; paper size: `experiments/paper_size/fig3.yaml`, `fig3_k128.yaml`, `fig3_slow.yaml`, "
                  "`fig3_reuse.yaml`";
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> pri_text, post_text, evidence;
  Best pri, post;
  std::vector<Run> all;
  std::string caps;
  bool shallow = false;  // a gain counted above 1e-6
  for (const auto& [st, file] : studies) {
    std::vector<Panel> panels;
    int most = 0;
    for (const Run& r : st.runs) most = std::max(most, r.iterations);
    caps += (caps.empty() ? "" : ", ") + std::to_string(most) + " (" + file + ")";
    for (auto& [pol, by] : by_key_and_route(st.runs, true)) {
      const std::string where = pol + ", K = " + std::to_string(by.begin()->second.intervals);
      panels.push_back(panel_of("paper size, polariser " + where, st.runs, pol));
      for (const char* k : kRoutes)
        if (by.count(k)) rows.push_back(level_row(where, by[k], st.history(by[k])));
      if (!by.count("bd")) continue;
      const Run& bd = by["bd"];
      const auto& hb = st.history(bd);
      evidence.push_back(where + ": M_BD " + ending(bd, hb) + ", longest plateau " + describe(longest_plateau(hb)));
      if (by.count("a_priori")) {
        const LevelGain g = gain_at_common_level(hb, st.history(by["a_priori"]));
        pri_text.push_back(where + ": " + gain_text(g));
        pri.offer(g, where, bd.scan_speed_deg_s);
        shallow = shallow || (g.level > 0 && g.level > 1.5e-6);
      }
      for (const std::string route : {"a_posteriori", "a_posteriori_cg"}) {
        if (!by.count(route)) continue;
        const Run& r = by[route];
        const LevelGain g = gain_at_common_level(hb, st.history(r));
        const std::string how = route == "a_posteriori" ? "Arnoldi" : "prior PCG";
        post_text.push_back(where + ", " + how + ": " + gain_text(g));
        post.offer(g, where + ", " + how, bd.scan_speed_deg_s);
        shallow = shallow || (g.level > 0 && g.level > 1.5e-6);
        // The cost of an iteration is figure 10's (medians over repeats), not these single runs'.
        evidence.push_back(where + ", " + how + ": Z_D holds " + ritz_text(r));
      }
    }
    const std::string name = std::filesystem::path(st.dir).filename().string() + "_panels.png";
    const std::string png = draw_convergence_panels(st.dir, name, panels, static_cast<int>(panels.size()));
    if (!png.empty()) s.plots.push_back(png);
    all.insert(all.end(), st.runs.begin(), st.runs.end());
  }
  const std::string regime = regime_text(all);
  s.tables.push_back("At the paper's size (16 revolutions × 62,500 samples a circle, nside 512, λ_T = 8192" +
                     (regime.empty() ? std::string() : ", " + regime) + ", at most " + caps +
                     " iterations; runs made at " + commits_text(all) +
                     "; the iteration at which each residual level was first reached, and the map's rms error "
                     "against the input sky in I):\n\n" +
                     md_table(kLevelHeader, rows) + "\n" + memory_text(all) + "\n");
  if (const std::string reuse = reuse_evidence(results, post, post_text); !reuse.empty()) evidence.push_back(reuse);
  if (const std::string krylov = krylov_evidence(results, "_paper_size"); !krylov.empty()) evidence.push_back(krylov);
  std::string reason = joined(evidence) + ".";
  if (shallow)
    reason += " Where a run stopped before 1e-6, its gain is counted at the deepest residual level both runs reached.";
  reason += " Where and why each two-level preconditioner pays: "
            "[two_level.md](two_level.md#the-paper-size-profile-where-and-why-each-two-level-preconditioner-pays), "
            "and the scan-speed study above.";
  if (s.claims.size() >= 2) {
    for (auto [claim, best, text, paper] :
         {std::tuple{&s.claims[0], &pri, &pri_text, 2.0}, std::tuple{&s.claims[1], &post, &post_text, 3.5}}) {
      claim->paper_size = joined(*text);
      claim->verdict = factor_verdict(best->factor, paper);
      claim->basis = best->basis();
      claim->reason = claim->verdict == Verdict::reproduced ? "" : reason;
    }
  }
}

}  // namespace mm::report
