#include "report/paper_size_study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "report/residual_levels.hpp"
#include "report/section.hpp"

namespace mm::report {

const char* const kHowToRunPaperSize =
    "The paper-size profile was not run here (`scripts/reproduce.sh --paper-size`, at most 2 hours on 2 cores): "
    "the verdicts are the scaled ones.";

const std::vector<double>& Study::history(const Run& r) const {
  static const std::vector<double> none;
  const auto it = histories.find(r.run);
  return it == histories.end() ? none : it->second;
}

std::optional<Study> read_study(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir + "/runs.tsv") || !fs::exists(dir + "/history.tsv")) return std::nullopt;
  return Study{dir, read_runs(dir + "/runs.tsv"), read_histories(dir + "/history.tsv")};
}

namespace {

// "1354", or "–" when the run never reached the level.
std::string at_level(const std::vector<double>& h, double level) {
  const int i = first_below(h, level);
  return i < 0 ? "–" : std::to_string(i);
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

}  // namespace

std::string ending(const Run& r, const std::vector<double>& h) {
  if (r.converged) return "converged at " + std::to_string(r.iterations);
  return "stopped at " + std::to_string(r.iterations) + ", residual " + sci(h.empty() ? kNaN : h.back());
}

// A Ritz pair counts as converged when its residual is below the value
// itself: only then is the vector close to an eigenvector.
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

// The runs whose estimate is a model of their peak (M_BD, a priori) apart
// from the a posteriori ones, whose estimate bounds dim Z_D (by solver.rank,
// else by the whole Krylov basis).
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
           "since the number of Ritz values below ε_tol is known only after the Arnoldi run or the prior solve.";
  return out;
}

std::vector<std::string> level_row(const std::string& first, const Run& r, const std::vector<double>& h) {
  std::vector<std::string> row{first, r.route_title(), r.kind() == "bd" ? "–" : std::to_string(r.dim_z), ending(r, h)};
  for (double level : {1e-4, 1e-5, 1e-6}) row.push_back(at_level(h, level));
  row.push_back(describe(longest_plateau(h)));
  row.push_back(std::isnan(r.map_err_i_uk) ? "–" : fixed(r.map_err_i_uk, 2));
  row.push_back(fixed(1e3 * r.iter_s, 0));
  row.push_back(r.kind() == "bd" ? "–" : fixed(r.coarse_setup_s, 1));
  return row;
}
const std::vector<std::string> kLevelHeader{"case",    "M",       "dim Z",   "ending",
                                            "1e-4 at", "1e-5 at", "1e-6 at", "longest plateau (2× drop)",
                                            "map error I (µK rms)", "ms / iteration", "coarse set-up (s)"};

std::map<std::string, std::map<std::string, Run>> by_key_and_route(const std::vector<Run>& runs, bool by_polariser) {
  std::map<std::string, std::map<std::string, Run>> out;
  for (const Run& r : runs) {
    auto& g = out[by_polariser ? r.polariser : std::string("all")];
    if (!g.count(r.route())) g[r.route()] = r;
  }
  return out;
}

Panel panel_of(const std::string& title, const std::vector<Run>& runs, const std::string& polariser) {
  Panel p{title, {}};
  int dash = 1;
  for (const Run& r : runs)
    if (polariser.empty() || r.polariser == polariser)
      p.lines.push_back({r.run, r.route_title() + (r.kind() == "bd" ? "" : ", dim Z = " + std::to_string(r.dim_z)),
                         preconditioner_colour(r.preconditioner, r.coarse_space),
                         r.kind() == "a_priori" || r.route() == "a_posteriori_cg" ? dash++ : 1});
  return p;
}

std::string regime_text(const std::vector<Run>& runs) {
  std::set<std::string> parts;
  for (const Run& r : runs) {
    if (std::isnan(r.scan_speed_deg_s) || std::isnan(r.sample_rate_hz)) continue;
    std::string p = fixed(r.scan_speed_deg_s, r.scan_speed_deg_s < 1 ? 3 : 1) + "°/s (" +
                    fixed(r.sample_rate_hz, 1) + " Hz)";
    if (r.layout == "consecutive") p += ", consecutive circles";
    else if (r.layout == "spread") p += ", circles spread";
    parts.insert(p);
  }
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

std::string commits_text(const std::vector<Run>& runs) {
  std::set<std::string> c;
  for (const Run& r : runs)
    if (!r.commit.empty() && r.commit != "-") c.insert(r.commit);
  if (c.empty()) return "commit not recorded";
  std::string out;
  for (const auto& x : c) out += (out.empty() ? "" : ", ") + x;
  return (c.size() == 1 ? "commit " : "commits ") + out;
}

}  // namespace mm::report
