#include "report/paper_size_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "report/convergence_plot.hpp"
#include "report/residual_levels.hpp"
#include "report/runs.hpp"

namespace mm::report {
namespace {

const char* kHowToRun =
    "The paper-size profile was not run here (`scripts/reproduce.sh --paper-size`, at most 2 hours on 2 cores): "
    "the verdicts are the scaled ones.";

// One study of the profile: its runs and their histories.
struct Study {
  std::string dir;
  std::vector<Run> runs;
  std::map<int, std::vector<double>> histories;
  const std::vector<double>& history(const Run& r) const {
    static const std::vector<double> none;
    const auto it = histories.find(r.run);
    return it == histories.end() ? none : it->second;
  }
};

std::optional<Study> read_study(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir + "/runs.tsv") || !fs::exists(dir + "/history.tsv")) return std::nullopt;
  return Study{dir, read_runs(dir + "/runs.tsv"), read_histories(dir + "/history.tsv")};
}

// "1354", or "–" when the run never reached the level.
std::string at_level(const std::vector<double>& h, double level) {
  const int i = first_below(h, level);
  return i < 0 ? "–" : std::to_string(i);
}

// How a run ended: "converged at 812", or "stopped at 2500, residual 6.8e-06".
std::string ending(const Run& r, const std::vector<double>& h) {
  if (r.converged) return "converged at " + std::to_string(r.iterations);
  return "stopped at " + std::to_string(r.iterations) + ", residual " + sci(h.empty() ? kNaN : h.back());
}

// Up to eight numbers of a comma-separated cell ("…" dropped).
std::vector<double> leading_values(const std::string& cell) {
  std::vector<double> v;
  std::size_t i = 0;
  while (i < cell.size()) {
    const std::size_t j = std::min(cell.find(',', i), cell.size());
    try {
      v.push_back(std::stod(cell.substr(i, j - i)));
    } catch (const std::exception&) {  // "...", "-"
    }
    i = j + 1;
  }
  return v;
}

// The Ritz values below ε_tol as the table keeps them: how many, the smallest
// ones with their residuals, and how many of those are converged (residual
// below the value itself: only then is the vector close to an eigenvector).
std::string ritz_text(const Run& r) {
  const auto values = leading_values(r.ritz_values), residuals = leading_values(r.ritz_residuals);
  if (values.empty()) return "no Ritz value below ε_tol";
  std::string smallest, res;
  int converged = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    smallest += (i ? " " : "") + sci(values[i]);
    if (i < residuals.size()) {
      res += (i ? " " : "") + sci(residuals[i]);
      converged += residuals[i] < values[i] ? 1 : 0;
    }
  }
  std::string out = std::to_string(r.dim_z) + " Ritz values below ε_tol";
  if (r.setup_a_products > 0) out += " from " + fixed(r.setup_a_products, 0) + " A-products";
  out += ", the smallest " + smallest;
  if (!res.empty())
    out += " with residuals " + res + " (" + std::to_string(converged) + " of the " +
           std::to_string(std::min(values.size(), residuals.size())) + " below their value)";
  return out;
}

// Peak resident memory against check's estimate, as a sentence: the runs
// whose estimate is a model of their peak (M_BD, a priori) apart from the a
// posteriori ones, whose estimate bounds dim Z_D (by solver.rank, else by the
// whole Krylov basis).
std::string memory_text(const std::vector<Run>& runs) {
  struct Range {
    double peak_lo = 1e300, peak_hi = 0, est_lo = 1e300, est_hi = 0, worst = 0;
    int n = 0;
  } model, bound;
  for (const Run& r : runs) {
    if (std::isnan(r.peak_rss_mib) || std::isnan(r.estimate_mib) || r.estimate_mib <= 0) continue;
    Range& g = r.kind() == "a_posteriori" ? bound : model;
    g.peak_lo = std::min(g.peak_lo, r.peak_rss_mib), g.peak_hi = std::max(g.peak_hi, r.peak_rss_mib);
    g.est_lo = std::min(g.est_lo, r.estimate_mib), g.est_hi = std::max(g.est_hi, r.estimate_mib);
    g.worst = std::max(g.worst, std::abs(r.peak_rss_mib / r.estimate_mib - 1));
    ++g.n;
  }
  auto span = [](double lo, double hi) { return lo == hi ? fixed(lo, 0) : fixed(lo, 0) + "–" + fixed(hi, 0); };
  std::string out;
  if (model.n > 0)
    out += "Peak resident memory of the M_BD and a priori runs " + span(model.peak_lo, model.peak_hi) +
           " MiB against check's estimate of " + span(model.est_lo, model.est_hi) + " MiB (within " +
           fixed(100 * model.worst, 0) + " %).";
  if (bound.n > 0)
    out += std::string(out.empty() ? "" : " ") + "The a posteriori runs peak at " + span(bound.peak_lo, bound.peak_hi) +
           " MiB against " + span(bound.est_lo, bound.est_hi) + " MiB (within " + fixed(100 * bound.worst, 0) +
           " %): their estimate bounds dim Z_D by solver.rank where it is given, else by the whole Krylov basis, "
           "since the number of Ritz values below ε_tol is known only after the Arnoldi run.";
  return out;
}

// One row of a convergence table: the run, its ending, when it crossed each
// level, its longest plateau, its time per iteration and coarse set-up.
std::vector<std::string> level_row(const std::string& first, const Run& r, const std::vector<double>& h) {
  std::vector<std::string> row{first, r.kind_title(), r.kind() == "bd" ? "–" : std::to_string(r.dim_z), ending(r, h)};
  for (double level : {1e-4, 1e-5, 1e-6}) row.push_back(at_level(h, level));
  row.push_back(describe(longest_plateau(h)));
  row.push_back(fixed(1e3 * r.iter_s, 0));
  row.push_back(r.kind() == "bd" ? "–" : fixed(r.coarse_setup_s, 1));
  return row;
}
const std::vector<std::string> kLevelHeader{"case", "M", "dim Z", "ending", "1e-4 at", "1e-5 at", "1e-6 at",
                                            "longest plateau (2× drop)", "ms / iteration", "coarse set-up (s)"};

// The runs of one study, grouped by a key (the polariser), then by kind.
std::map<std::string, std::map<std::string, Run>> by_key_and_kind(const std::vector<Run>& runs, bool by_polariser) {
  std::map<std::string, std::map<std::string, Run>> out;
  for (const Run& r : runs) {
    auto& g = out[by_polariser ? r.polariser : std::string("all")];
    if (!g.count(r.kind())) g[r.kind()] = r;
  }
  return out;
}

Panel panel_of(const std::string& title, const std::vector<Run>& runs, const std::string& polariser) {
  Panel p{title, {}};
  int dash = 1;
  for (const Run& r : runs)
    if (polariser.empty() || r.polariser == polariser)
      p.lines.push_back({r.run, r.kind_title() + (r.kind() == "bd" ? "" : ", dim Z = " + std::to_string(r.dim_z)),
                         preconditioner_colour(r.preconditioner, r.coarse_space), r.kind() == "a_priori" ? dash++ : 1});
  return p;
}

// fig3_reuse.yaml: Z_D from the first solve's Lanczos vectors against M_BD,
// both on the second right-hand side ("… r=1"), as a sentence; "" without it.
std::string reuse_evidence(const std::string& results) {
  const auto st = read_study(results + "/fig3_reuse_paper_size");
  if (!st) return "";
  const Run* bd = nullptr;
  const Run* reused = nullptr;
  const Run* priori = nullptr;
  for (const Run& r : st->runs) {
    if (r.label.size() < 4 || r.label.compare(r.label.size() - 4, 4, " r=1") != 0) continue;
    if (r.label.find("a_posteriori_cg") != std::string::npos) reused = &r;
    else if (r.kind() == "bd") bd = &r;
    else if (r.kind() == "a_priori") priori = &r;
  }
  if (!bd || !reused) return "";
  std::string out = "Z_D from the first solve's Lanczos vectors, applied to a second right-hand side "
                    "(`experiments/paper_size/fig3_reuse.yaml`, K = " + std::to_string(bd->intervals) +
                    "): dim Z = " + std::to_string(reused->dim_z) + ", " +
                    gain_text(gain_at_common_level(st->history(*bd), st->history(*reused))) + " over M_BD";
  if (priori) out += " (a priori " + gain_text(gain_at_common_level(st->history(*bd), st->history(*priori))) + ")";
  auto last = [&](const Run& r) { return sci(st->history(r).empty() ? kNaN : st->history(r).back()); };
  out += "; residual after " + std::to_string(bd->iterations) + " iterations: M_BD " + last(*bd) + ", reused Z_D " +
         last(*reused) + (priori ? ", a priori " + last(*priori) : std::string()) + "; " + ritz_text(*reused);
  return out;
}

// fig3_krylov.yaml: Z_D from noise-only Arnoldi runs of several lengths and
// ε_tol against M_BD on the same problem, as a sentence; "" without it.
std::string krylov_evidence(const std::string& results) {
  const auto st = read_study(results + "/fig3_krylov_paper_size");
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
  return "Arnoldi runs of other lengths or ε_tol (`experiments/paper_size/fig3_krylov.yaml`, K = " +
         std::to_string(bd->intervals) + ", gains over M_BD): " + parts;
}

}  // namespace

void add_fig3_paper_size(Section& s, const std::string& results) {
  const auto main = read_study(results + "/fig3_paper_size");
  const auto slow = read_study(results + "/fig3_slow_paper_size");
  if (!main && !slow) {
    s.tables.push_back(std::string(kHowToRun) + "\n");
    return;
  }
  s.experiment += "; paper size: `experiments/paper_size/fig3.yaml`, `experiments/paper_size/fig3_slow.yaml`, "
                  "`experiments/paper_size/fig3_reuse.yaml`, `experiments/paper_size/fig3_krylov.yaml`";
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> pri_text, post_text, evidence;
  double pri_best = kNaN, post_best = kNaN;
  std::vector<Run> all;
  for (const Study* st : {main ? &*main : nullptr, slow ? &*slow : nullptr}) {
    if (!st) continue;
    std::vector<Panel> panels;
    for (auto& [pol, by] : by_key_and_kind(st->runs, true)) {
      const std::string where = pol + ", K = " + std::to_string(by.begin()->second.intervals);
      panels.push_back(panel_of("paper size, polariser " + where, st->runs, pol));
      for (const std::string k : {"bd", "a_priori", "a_posteriori"})
        if (by.count(k)) rows.push_back(level_row(where, by[k], st->history(by[k])));
      if (!by.count("bd")) continue;
      const Run& bd = by["bd"];
      const auto& hb = st->history(bd);
      const Plateau pb = longest_plateau(hb);
      evidence.push_back(where + ": M_BD " + ending(bd, hb) + ", longest plateau " + describe(pb));
      auto upd = [](double& b, double v) { b = std::isnan(b) ? v : std::max(b, v); };
      if (by.count("a_priori")) {
        const LevelGain g = gain_at_common_level(hb, st->history(by["a_priori"]));
        pri_text.push_back(where + ": " + gain_text(g));
        upd(pri_best, g.factor);
      }
      if (by.count("a_posteriori")) {
        const Run& post = by["a_posteriori"];
        const LevelGain g = gain_at_common_level(hb, st->history(post));
        post_text.push_back(where + ": " + gain_text(g));
        upd(post_best, g.factor);
        evidence.push_back(where + ": Z_D from an Arnoldi run on a noise-only right-hand side holds " +
                           ritz_text(post) + "; a two-level iteration costs " +
                           ratio(post.iter_s / bd.iter_s) + " an M_BD one");
      }
    }
    const std::string name = std::filesystem::path(st->dir).filename().string() + "_panels.png";
    const std::string png = draw_convergence_panels(st->dir, name, panels, static_cast<int>(panels.size()));
    if (!png.empty()) s.plots.push_back(png);
    all.insert(all.end(), st->runs.begin(), st->runs.end());
  }
  // Each study's cap, as the most iterations any of its runs took.
  std::string caps;
  for (const auto& [st, file] : {std::pair{&main, "fig3.yaml"}, std::pair{&slow, "fig3_slow.yaml"}}) {
    if (!*st || (*st)->runs.empty()) continue;
    int most = 0;
    for (const Run& r : (*st)->runs) most = std::max(most, r.iterations);
    caps += (caps.empty() ? "" : ", ") + std::to_string(most) + " (" + file + ")";
  }
  s.tables.push_back("At the paper's size (16 revolutions × 62,500 samples a circle, nside 512, λ_T = 8192, at "
                     "most " + caps + " iterations; the iteration at which each residual level was first reached):\n\n" +
                     md_table(kLevelHeader, rows) + "\n" + memory_text(all) + "\n");
  auto join = [](const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : "; ") + x;
    return out;
  };
  if (const std::string reuse = reuse_evidence(results); !reuse.empty()) evidence.push_back(reuse);
  if (const std::string krylov = krylov_evidence(results); !krylov.empty()) evidence.push_back(krylov);
  std::string reason = join(evidence) +
                       ". The gains are counted at the deepest residual level that both runs reached, since M_BD "
                       "does not reach 1e-6 within the profile's iterations.";
  if (s.claims.size() >= 2) {
    s.claims[0].paper_size = join(pri_text);
    s.claims[0].verdict = factor_verdict(pri_best, 2.0);
    s.claims[0].reason = s.claims[0].verdict == Verdict::reproduced ? "" : reason;
    s.claims[1].paper_size = join(post_text);
    s.claims[1].verdict = factor_verdict(post_best, 3.5);
    s.claims[1].reason = s.claims[1].verdict == Verdict::reproduced ? "" : reason;
  }
}

void add_fig5_paper_size(Section& s, const std::string& results) {
  const auto st = read_study(results + "/fig5_paper_size");
  if (!st) {
    s.tables.push_back(std::string(kHowToRun) + "\n");
    return;
  }
  s.experiment += "; paper size: `experiments/paper_size/fig5.yaml`";
  std::vector<std::vector<std::string>> rows;
  std::vector<Panel> panels;
  std::map<std::string, std::string> measured;
  std::map<std::string, Verdict> verdicts;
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
  s.tables.push_back("At the paper's circle length (K = " + circles +
                     " circles of 16 × 62,500 samples, nside 512, λ_T = 8192):\n\n" +
                     md_table(kLevelHeader, rows) + "\n" + memory_text(st->runs) + "\n");
  const std::string keys[] = {"medium", "none"};
  for (std::size_t i = 0; i < s.claims.size() && i < 2; ++i) {
    if (!measured.count(keys[i])) continue;
    s.claims[i].paper_size = measured[keys[i]];
    s.claims[i].verdict = verdicts[keys[i]];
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
  auto groups = by_key_and_kind(st->runs, true);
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

}  // namespace

void add_fig8_9_paper_size(Section& s, const std::string& results) {
  const auto strong = read_scaling_runs(results, "strong"), weak = read_scaling_runs(results, "weak");
  const auto proj = projection_from_fig3(results);
  if (strong.empty() && weak.empty()) {
    s.tables.push_back(std::string(kHowToRun) + "\n");
    return;
  }
  s.experiment += "; paper size: `experiments/paper_size/fig8_strong.yaml`, `experiments/paper_size/fig8_weak.yaml`";
  std::vector<std::vector<std::string>> rows;
  double best_post = kNaN, best_pri = kNaN, best_post_setup = kNaN, best_pri_setup = kNaN;
  auto upd = [](double& b, double v) { b = std::isnan(b) ? v : std::max(b, v); };
  for (const auto& [name, runs] : {std::pair{std::string("strong"), strong}, std::pair{std::string("weak"), weak}}) {
    for (auto& [np, by] : by_processes(runs)) {
      if (!by.count("bd")) continue;
      std::vector<std::string> row{name, std::to_string(np), std::to_string(by["bd"].intervals)};
      for (const std::string k : {"bd", "a_priori", "a_posteriori"})
        row.push_back(by.count(k) ? fixed(1e3 * by[k].iter_s, 0) + (k == "bd" ? "" : " + " + fixed(by[k].coarse_setup_s, 1) + " s")
                                  : "–");
      // Time to figure 3's level, K = 32 only (the strong problem, and weak scaling's 2-process one).
      const bool k32 = proj && by["bd"].intervals == 32;
      auto time_to = [&](const std::string& k, bool setup) {
        if (!k32 || !by.count(k) || !proj->iterations.count(k)) return kNaN;
        return proj->iterations.at(k) * by[k].iter_s + (setup && k != "bd" ? by[k].coarse_setup_s : 0.0);
      };
      for (const std::string k : {"a_priori", "a_posteriori"})
        for (bool setup : {false, true}) {
          const double sp = time_to("bd", setup) / time_to(k, setup);
          row.push_back(std::isnan(sp) ? "–" : ratio(sp));
          if (name == "strong" || k32) upd(k == "a_priori" ? (setup ? best_pri_setup : best_pri)
                                                           : (setup ? best_post_setup : best_post), sp);
        }
      rows.push_back(row);
    }
  }
  // Weak scaling's N-process problem can be the strong study's (the same
  // spec_hash): then it is one run, measured once and taken by both (--reuse).
  std::vector<int> shared;
  for (auto& [np, by] : by_processes(weak)) {
    bool same = !by.empty();
    for (auto& [k, r] : by)
      same = same && !r.spec_hash.empty() &&
             std::any_of(strong.begin(), strong.end(), [&](const Run& x) { return x.spec_hash == r.spec_hash; });
    if (same) shared.push_back(np);
  }
  std::string shared_note;
  for (int np : shared)
    shared_note += (shared_note.empty() ? "" : ", ") + std::to_string(np);
  if (!shared_note.empty())
    shared_note = "The weak rows on " + shared_note +
                  " processes are the strong study's runs (the same problem, the same spec_hash), measured once and "
                  "taken from its journal (`scaling.sh --reuse`).";
  // Each run stops after a fixed number of iterations (fig8_strong.yaml).
  const int iterations = (strong.empty() ? weak : strong).front().iterations;
  s.tables.push_back(
      "At the paper's circle length (nside 512, 16 × 62,500 samples a circle, λ_T = 8192, medium polariser), " +
      std::to_string(iterations) + " iterations a run; the speed-ups take figure 3's paper-size iteration counts to " +
      (proj ? level_text(proj->level) : std::string("–")) +
      " (the deepest level every preconditioner reached) at each run's measured time per iteration:\n\n" +
      md_table({"scaling", "processes", "K", "M_BD ms / iteration", "a priori ms / it. + set-up",
                "a posteriori ms / it. + set-up", "speed-up a priori", "with set-up", "speed-up a posteriori",
                "with set-up"},
               rows) + "\n" + shared_note + (shared_note.empty() ? "" : "\n"));
  if (s.claims.size() < 3 || !proj) return;
  s.claims[0].paper_size = "up to " + ratio(best_post) + " (to " + level_text(proj->level) + ")";
  s.claims[0].verdict = factor_verdict(best_post, 2.5);
  s.claims[1].paper_size = "up to " + ratio(best_pri) + " (to " + level_text(proj->level) + ")";
  s.claims[1].verdict = factor_verdict(best_pri, 1.5);
  s.claims[2].paper_size = "a posteriori up to " + ratio(best_post_setup) + ", a priori up to " + ratio(best_pri_setup);
  s.claims[2].verdict = best_post_setup >= 1.6 && best_pri_setup > 1 ? Verdict::reproduced
                        : best_post_setup > 1 || best_pri_setup > 1   ? Verdict::partly
                                                                      : Verdict::not_reproduced;
  const std::string why = "speed-up = iteration gain × (M_BD's time per iteration / the two-level one's); at the "
                          "paper's size the iteration gain is figure 3's (its table and reason), and the a posteriori "
                          "set-up is an Arnoldi run of several hundred A-products";
  for (Claim& c : s.claims) c.reason = c.verdict == Verdict::reproduced ? "" : why;
}

void add_fig10_paper_size(Section& s, const std::string& results) {
  const auto strong = read_scaling_runs(results, "strong"), weak = read_scaling_runs(results, "weak");
  if (strong.empty() && weak.empty()) {
    s.tables.push_back(std::string(kHowToRun) + "\n");
    return;
  }
  std::vector<std::vector<std::string>> rows;
  double worst = 0;
  for (const auto& [name, runs] : {std::pair{std::string("strong"), strong}, std::pair{std::string("weak"), weak}}) {
    for (auto& [np, by] : by_processes(runs))
      for (const std::string k : {"bd", "a_priori", "a_posteriori"}) {
        if (!by.count(k)) continue;
        const Run& r = by[k];
        if (by.count("bd")) worst = std::max(worst, r.iter_s / by["bd"].iter_s);
        rows.push_back({name, std::to_string(np), r.kind_title(), fixed(1e3 * r.iter_s, 1), fixed(r.depoint_ms, 1),
                        fixed(r.noise_ms, 1), fixed(r.point_ms, 1), fixed(r.reduce_ms, 2), fixed(r.precond_ms, 2)});
      }
  }
  s.tables.push_back("At the paper's circle length (as figures 8 and 9):\n\n" +
                     md_table({"scaling", "processes", "M", "ms / iteration", "de-point", "N⁻¹", "point", "reduce",
                               "preconditioner"},
                              rows) + "\n");
  if (s.claims.empty()) return;
  s.claims[0].paper_size = "two-level time per iteration at most " + ratio(worst) + " M_BD's";
  s.claims[0].verdict = worst <= 1.3 ? Verdict::reproduced : (worst <= 2 ? Verdict::partly : Verdict::not_reproduced);
  s.claims[0].reason = s.claims[0].verdict == Verdict::reproduced
                           ? ""
                           : "the coarse correction's n × dim Z products in pixel space weigh more against a "
                             "product with A when dim Z is large (table)";
}

}  // namespace mm::report
