#include "report/paper_size_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "report/convergence_plot.hpp"
#include "report/paper_size_study.hpp"
#include "report/residual_levels.hpp"
#include "report/runs.hpp"

namespace mm::report {

void add_fig5_paper_size(Section& s, const std::string& results) {
  const auto st = read_study(results + "/fig5_paper_size");
  if (!st) {
    s.tables.push_back(std::string(kHowToRunPaperSize) + "\n");
    return;
  }
  s.experiment += "; paper size: `experiments/paper_size/fig5.yaml`";
  std::vector<std::vector<std::string>> rows;
  std::vector<Panel> panels;
  std::map<std::string, std::string> measured;
  std::map<std::string, Verdict> verdicts;
  std::map<std::string, std::string> bases;
  for (const std::string pol : {"medium", "none"}) {
    const std::string stokes = pol == "none" ? "I only" : "I Q U";
    panels.push_back(panel_of("paper size, " + stokes, st->runs, pol));
    const Run* bd = nullptr;
    const Run* full = nullptr;
    const Run* one = nullptr;
    for (const Run& r : st->runs) {
      if (r.polariser != pol) continue;
      rows.push_back(level_row(stokes + ", K = " + std::to_string(r.intervals), r, st->history(r)));
      if (r.kind() == "bd") bd = &r;
      if (r.kind() == "a_priori" && (!full || r.dim_z > full->dim_z)) full = &r;
      if (r.kind() == "a_priori" && r.dim_z == 1) one = &r;
    }
    if (!bd || !full || !one) continue;
    const auto &hb = st->history(*bd), &hf = st->history(*full), &h1 = st->history(*one);
    const double level = deepest_common_level({&hb, &hf, &h1});
    if (level <= 0) continue;
    const int b = first_below(hb, level), f = first_below(hf, level), o = first_below(h1, level);
    bases[pol] = "paper size, " +
                 (std::isnan(bd->scan_speed_deg_s) ? std::string() : fixed(bd->scan_speed_deg_s, 1) + "°/s, ") +
                 stokes + ", K = " + std::to_string(bd->intervals) + ", at " + level_text(level);
    const double total = b - f, share = total > 0 ? (b - o) / total : kNaN;
    measured[pol] = "at " + level_text(level) + ": M_BD " + std::to_string(b) + ", rank 1 " + std::to_string(o) +
                    ", rank " + std::to_string(full->dim_z) + " " + std::to_string(f) +
                    (total > 0 ? ": rank 1 holds " + fixed(100 * share, 0) + " % of the gain" : ": no gain at any rank");
    // "Most of the gain at rank 1": reproduced from 60 % of the full rank's
    // gain, partly from 30 %, else not (a gain that needs the full rank).
    verdicts[pol] = total <= 0 || share < 0.3 ? Verdict::not_reproduced
                    : share >= 0.6            ? Verdict::reproduced
                                              : Verdict::partly;
  }
  const std::string png = draw_convergence_panels(st->dir, "fig5_paper_size_panels.png", panels, 2);
  if (!png.empty()) s.plots.push_back(png);
  // K from the runs themselves (the medium polariser's intervals are its circles).
  const std::string circles = st->runs.empty() ? "?" : std::to_string(st->runs.front().intervals);
  const std::string regime = regime_text(st->runs);
  s.tables.push_back("At the paper's circle length (K = " + circles +
                     " circles of 16 × 62,500 samples, nside 512, λ_T = 8192" +
                     (regime.empty() ? std::string() : ", " + regime) + "; runs made at " + commits_text(st->runs) +
                     "):\n\n" +
                     md_table(kLevelHeader, rows) + "\n" + memory_text(st->runs) + "\n");
  const std::string keys[] = {"medium", "none"};
  for (std::size_t i = 0; i < s.claims.size() && i < 2; ++i) {
    if (!measured.count(keys[i])) continue;
    s.claims[i].paper_size = measured[keys[i]];
    s.claims[i].verdict = verdicts[keys[i]];
    s.claims[i].basis = bases[keys[i]];
    s.claims[i].reason = verdicts[keys[i]] == Verdict::reproduced ? ""
                         : verdicts[keys[i]] == Verdict::partly
                             ? "the gain grows with the rank at the paper's circle length (table)"
                             : "the gain needs the full rank at the paper's circle length: rank 1 holds less than 30 % "
                               "of it, or no rank cuts M_BD's iterations at the deepest level all reached (table)";
  }
}

namespace {

// The strong-scaling runs at the paper's size with figure 3's iteration counts:
// a run's time to a level is its set-up plus those iterations at its measured
// time per iteration (the iterations do not depend on the process count).
struct Projection {
  double level = 0;
  std::map<std::string, int> iterations;  // kind → figure 3's (medium polariser) iterations to the level
};

std::optional<Projection> projection_from_fig3(const std::string& results) {
  const auto st = read_study(results + "/fig3_paper_size");
  if (!st) return std::nullopt;
  auto groups = by_key_and_route(st->runs, true);
  if (!groups.count("medium")) return std::nullopt;
  auto& by = groups["medium"];
  std::vector<const std::vector<double>*> hs;
  for (auto& [k, r] : by) hs.push_back(&st->history(r));
  Projection p;
  p.level = deepest_common_level(hs);
  if (p.level <= 0) return std::nullopt;
  for (auto& [k, r] : by) p.iterations[k] = first_below(st->history(r), p.level);
  return p;
}

std::vector<Run> read_scaling_runs(const std::string& results, const std::string& name) {
  const std::string path = results + "/scaling_fig8_" + name + "_paper_size/scaling.tsv";
  if (!std::filesystem::exists(path)) return {};
  return read_runs(path);
}

// Weak scaling's N-process problem can be the strong study's (the same
// spec_hash): then it is one run, measured once and taken by both (--reuse),
// and the table says so; "" when no row is shared.
std::string shared_runs_note(const std::vector<Run>& strong, const std::vector<Run>& weak) {
  std::string counts;
  for (auto& [np, by] : by_processes(weak)) {
    bool same = !by.empty();
    for (auto& [k, r] : by)
      same = same && !r.spec_hash.empty() &&
             std::any_of(strong.begin(), strong.end(), [&](const Run& x) { return x.spec_hash == r.spec_hash; });
    if (same) counts += (counts.empty() ? "" : ", ") + std::to_string(np);
  }
  if (counts.empty()) return "";
  return "The weak rows on " + counts +
         " processes are the strong study's runs (the same problem, the same spec_hash), measured once and taken "
         "from its journal (`scaling.sh --reuse`).";
}

}  // namespace

void add_fig8_9_paper_size(Section& s, const std::string& results) {
  const auto strong = read_scaling_runs(results, "strong"), weak = read_scaling_runs(results, "weak");
  const auto proj = projection_from_fig3(results);
  if (strong.empty() && weak.empty()) {
    s.tables.push_back(std::string(kHowToRunPaperSize) + "\n");
    return;
  }
  s.experiment += "; paper size: `experiments/paper_size/fig8_strong.yaml`, `experiments/paper_size/fig8_weak.yaml`";
  std::vector<std::vector<std::string>> rows;
  double best_post = kNaN, best_pri = kNaN, best_post_setup = kNaN, best_pri_setup = kNaN;
  int most_repeats = 0;
  auto upd = [](double& b, double v) { b = std::isnan(b) ? v : std::max(b, v); };
  for (const auto& [name, runs] : {std::pair{std::string("strong"), strong}, std::pair{std::string("weak"), weak}}) {
    for (auto& [np, by] : repeats_by_processes(runs)) {
      if (!by.count("bd")) continue;
      // Medians over the repeats: one measurement on a shared machine moves by tens of per cent.
      std::map<std::string, Spread> per_it, setup;
      for (auto& [k, rs] : by) {
        per_it[k] = spread_of(rs, &Run::iter_s), setup[k] = spread_of(rs, &Run::coarse_setup_s);
        most_repeats = std::max(most_repeats, per_it[k].n);
      }
      std::vector<std::string> row{name, std::to_string(np), std::to_string(by["bd"].front().intervals)};
      for (const std::string k : {"bd", "a_priori", "a_posteriori"})
        row.push_back(!by.count(k) ? "–"
                                   : spread_text(per_it[k], 1e3, 0) +
                                         (k == "bd" ? "" : " + " + fixed(setup[k].median, 1) + " s"));
      // Time to figure 3's level, K = 32 only (the strong problem, and weak scaling's 2-process one).
      const bool k32 = proj && by["bd"].front().intervals == 32;
      auto time_to = [&](const std::string& k, bool with_setup) {
        if (!k32 || !by.count(k) || !proj->iterations.count(k)) return kNaN;
        return proj->iterations.at(k) * per_it[k].median + (with_setup && k != "bd" ? setup[k].median : 0.0);
      };
      for (const std::string k : {"a_priori", "a_posteriori"})
        for (bool with_setup : {false, true}) {
          const double sp = time_to("bd", with_setup) / time_to(k, with_setup);
          row.push_back(std::isnan(sp) ? "–" : ratio(sp));
          if (name == "strong" || k32)
            upd(k == "a_priori" ? (with_setup ? best_pri_setup : best_pri)
                                : (with_setup ? best_post_setup : best_post),
                sp);
        }
      rows.push_back(row);
    }
  }
  const std::string shared_note = shared_runs_note(strong, weak);
  // Each run stops after a fixed number of iterations (fig8_strong.yaml).
  const std::vector<Run>& any = strong.empty() ? weak : strong;
  const std::string regime = regime_text(any);
  s.tables.push_back(
      "At the paper's circle length (nside 512, 16 × 62,500 samples a circle, λ_T = 8192, medium polariser" +
      (regime.empty() ? std::string() : ", " + regime) + "), " + std::to_string(any.front().iterations) +
      " iterations a run, " + std::to_string(most_repeats) + " repeat(s) of each (`scaling.sh --repeats`); runs made at " +
      commits_text(any) + ". Times per iteration are medians over the repeats, with their range; the speed-ups take "
      "figure 3's paper-size iteration counts to " + (proj ? level_text(proj->level) : std::string("–")) +
      " (the deepest level every preconditioner reached) at those medians:\n\n" +
      md_table({"scaling", "processes", "K", "M_BD ms / iteration", "a priori ms / it. + set-up",
                "a posteriori ms / it. + set-up", "speed-up a priori", "with set-up", "speed-up a posteriori",
                "with set-up"},
               rows) + "\n" + shared_note + (shared_note.empty() ? "" : "\n"));
  if (s.claims.size() < 3 || !proj) return;
  const std::string basis = "paper size, " + (regime.empty() ? std::string() : regime + ", ") + "K = 32, to " +
                            level_text(proj->level) + ", medians of " + std::to_string(most_repeats);
  s.claims[0].paper_size = "up to " + ratio(best_post) + " (to " + level_text(proj->level) + ")";
  s.claims[0].verdict = factor_verdict(best_post, 2.5);
  s.claims[1].paper_size = "up to " + ratio(best_pri) + " (to " + level_text(proj->level) + ")";
  s.claims[1].verdict = factor_verdict(best_pri, 1.5);
  s.claims[2].paper_size = "a posteriori up to " + ratio(best_post_setup) + ", a priori up to " + ratio(best_pri_setup);
  s.claims[2].verdict = setup_verdict(best_post_setup, best_pri_setup);
  const std::string why = "speed-up = iteration gain × (M_BD's time per iteration / the two-level one's); at the "
                          "paper's size the iteration gain is figure 3's (its table and reason), and the a posteriori "
                          "set-up is an Arnoldi run of a few hundred A-products, set against the iterations it saves. " +
                          std::string(kSetupRule);
  for (Claim& c : s.claims) {
    c.basis = basis;
    c.reason = c.verdict == Verdict::reproduced ? "" : why;
  }
}

void add_fig10_paper_size(Section& s, const std::string& results) {
  const auto strong = read_scaling_runs(results, "strong"), weak = read_scaling_runs(results, "weak");
  if (strong.empty() && weak.empty()) {
    s.tables.push_back(std::string(kHowToRunPaperSize) + "\n");
    return;
  }
  std::vector<std::vector<std::string>> rows;
  // The worst median ratio, and what its excess over M_BD is made of.
  double worst = 0, worst_excess_ms = 0, worst_precond_ms = 0, worst_bd_range_ms = 0;
  std::string worst_where;
  int most_repeats = 0;
  for (const auto& [name, runs] : {std::pair{std::string("strong"), strong}, std::pair{std::string("weak"), weak}}) {
    for (auto& [np, by] : repeats_by_processes(runs)) {
      std::map<std::string, Spread> it, pc;
      for (auto& [k, rs] : by) it[k] = spread_of(rs, &Run::iter_s), pc[k] = spread_of(rs, &Run::precond_ms);
      for (const std::string k : {"bd", "a_priori", "a_posteriori"}) {
        if (!by.count(k)) continue;
        const auto& rs = by[k];
        most_repeats = std::max(most_repeats, it[k].n);
        if (by.count("bd") && it[k].median / it["bd"].median > worst) {
          worst = it[k].median / it["bd"].median;
          worst_excess_ms = 1e3 * (it[k].median - it["bd"].median);
          worst_precond_ms = pc[k].median - pc["bd"].median;
          worst_bd_range_ms = 1e3 * (it["bd"].hi - it["bd"].lo);
          worst_where = rs.front().kind_title() + " on " + std::to_string(np) + " process(es), " + name;
        }
        rows.push_back({name, std::to_string(np), rs.front().kind_title(), spread_text(it[k], 1e3, 1),
                        fixed(spread_of(rs, &Run::depoint_ms).median, 1), fixed(spread_of(rs, &Run::noise_ms).median, 1),
                        fixed(spread_of(rs, &Run::point_ms).median, 1), fixed(spread_of(rs, &Run::reduce_ms).median, 2),
                        fixed(pc[k].median, 2)});
      }
    }
  }
  s.tables.push_back("At the paper's circle length (as figures 8 and 9; medians over " + std::to_string(most_repeats) +
                     " repeat(s), the time per iteration with its range):\n\n" +
                     md_table({"scaling", "processes", "M", "ms / iteration", "de-point", "N⁻¹", "point", "reduce",
                               "preconditioner"},
                              rows) + "\n");
  if (s.claims.empty()) return;
  Claim& c = s.claims[0];
  c.paper_size = "two-level time per iteration at most " + ratio(worst) + " M_BD's (" + worst_where + ")";
  c.verdict = worst <= 1.3 ? Verdict::reproduced : (worst <= 2 ? Verdict::partly : Verdict::not_reproduced);
  c.basis = "paper size, medians of " + std::to_string(most_repeats);
  // The reason from the breakdown: the part of the excess that the
  // preconditioner column holds is the coarse correction's; the rest is work
  // that is the same for every preconditioner (de-pointing, N⁻¹, pointing).
  const double rest = worst_excess_ms - worst_precond_ms;
  c.reason = c.verdict == Verdict::reproduced
                 ? ""
                 : "the worst median excess is " + fixed(worst_excess_ms, 1) + " ms an iteration (" + worst_where +
                       "): " + fixed(worst_precond_ms, 1) + " ms of it in the preconditioner column (the coarse "
                       "correction), " + fixed(rest, 1) + " ms in work that is the same for every preconditioner" +
                       (rest > worst_precond_ms && worst_bd_range_ms >= 0.5 * rest
                            ? ", within the " + fixed(worst_bd_range_ms, 1) + " ms range of M_BD's own repeats: "
                              "machine noise rather than a cost of the two-level preconditioner"
                            : "") +
                       " (table)";
}

}  // namespace mm::report
