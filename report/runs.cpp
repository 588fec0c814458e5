#include "report/runs.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "report/section.hpp"
#include "report/tsv_reader.hpp"

namespace mm::report {

std::string Run::kind() const {
  if (preconditioner != "two_level") return preconditioner;
  return coarse_space == "a_priori" ? "a_priori" : "a_posteriori";
}

std::string Run::kind_title() const {
  const std::string k = kind();
  if (k == "bd") return "M_BD";
  if (k == "none") return "CG";
  return k == "a_priori" ? "a priori" : "a posteriori";
}

std::string Run::route() const {
  return kind() == "a_posteriori" && coarse_space == "a_posteriori_cg" ? "a_posteriori_cg" : kind();
}

std::string Run::route_title() const {
  const std::string r = route();
  if (r == "a_posteriori_cg") return "a posteriori (prior PCG)";
  if (coarse_space == "a_posteriori_restart") return "a posteriori (restarted)";
  return r == "a_posteriori" ? "a posteriori (Arnoldi)" : kind_title();
}

std::vector<Run> read_runs(const std::string& path) {
  const Table t = Table::read(path);
  std::vector<Run> out;
  for (std::size_t r = 0; r < t.size(); ++r) {
    Run x;
    x.run = static_cast<int>(t.number(r, "run"));
    x.scan = t.text(r, "scan");
    x.polariser = t.text(r, "polariser");
    x.preconditioner = t.text(r, "preconditioner");
    x.coarse_space = t.text(r, "coarse_space");
    x.label = t.text(r, "label");
    x.dim_z = static_cast<int>(t.number(r, "dim_z"));
    x.intervals = static_cast<int>(t.number(r, "intervals"));
    x.lambda_t = static_cast<int>(t.number(r, "lambda_t"));
    x.iterations = static_cast<int>(t.number(r, "iterations"));
    x.processes = t.has("processes") ? static_cast<int>(t.number(r, "processes")) : 1;
    x.repeat = t.has("repeat") ? static_cast<int>(t.number(r, "repeat")) : 1;
    x.converged = t.text(r, "converged") == "true";
    // A list of knee frequencies alternating over the intervals is written
    // "0.5,1": keep its text, and its first value as the number.
    x.fknee = t.text(r, "fknee_hz");
    x.fknee_hz = std::stod(x.fknee.substr(0, x.fknee.find(',')));
    x.samples = t.number(r, "samples");
    x.map_err_i_uk = t.number(r, "map_err_i_uk");
    x.map_err_qu_uk = t.number(r, "map_err_qu_uk");
    x.setup_s = t.number(r, "setup_s");
    x.coarse_setup_s = t.number(r, "coarse_setup_s");
    x.solve_s = t.number(r, "solve_s");
    x.iter_s = t.number(r, "iter_s");
    x.depoint_ms = t.number(r, "depoint_ms");
    x.noise_ms = t.number(r, "noise_ms");
    x.point_ms = t.number(r, "point_ms");
    x.reduce_ms = t.number(r, "reduce_ms");
    x.precond_ms = t.number(r, "precond_ms");
    x.spec_hash = t.has("spec_hash") ? t.text(r, "spec_hash") : "";
    x.ritz_values = t.has("ritz_values") ? t.text(r, "ritz_values") : "-";
    x.ritz_residuals = t.has("ritz_residuals") ? t.text(r, "ritz_residuals") : "-";
    x.setup_a_products = t.has("setup_a_products") ? t.number(r, "setup_a_products") : kNaN;
    x.eps_tol = t.has("eps_tol") ? t.number(r, "eps_tol") : kNaN;
    x.peak_rss_mib = t.has("peak_rss_mib") ? t.number(r, "peak_rss_mib") : kNaN;
    x.estimate_mib = t.has("estimate_mib") ? t.number(r, "estimate_mib") : kNaN;
    x.sample_rate_hz = t.has("sample_rate_hz") ? t.number(r, "sample_rate_hz") : kNaN;
    x.scan_speed_deg_s = t.has("scan_speed_deg_s") ? t.number(r, "scan_speed_deg_s") : kNaN;
    x.layout = t.has("layout") ? t.text(r, "layout") : "";
    x.commit = t.has("commit") ? t.text(r, "commit") : "";
    out.push_back(x);
  }
  return out;
}


std::map<int, std::map<std::string, std::vector<Run>>> repeats_by_processes(const std::vector<Run>& runs) {
  std::map<int, std::map<std::string, std::vector<Run>>> out;
  for (const Run& r : runs) {
    auto& v = out[r.processes][r.kind()];
    // One run of each kind a repeat: a sweep's second run of a kind is not a repeat.
    if (std::none_of(v.begin(), v.end(), [&](const Run& x) { return x.repeat == r.repeat; })) v.push_back(r);
  }
  return out;
}

std::map<int, std::map<std::string, Run>> by_processes(const std::vector<Run>& runs) {
  std::map<int, std::map<std::string, Run>> out;
  for (const auto& [np, by] : repeats_by_processes(runs))
    for (const auto& [k, repeats] : by) out[np][k] = repeats.front();
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Spread spread_of(const std::vector<Run>& repeats, double Run::*field) {
  std::vector<double> v;
  for (const Run& r : repeats)
    if (!std::isnan(r.*field)) v.push_back(r.*field);
  if (v.empty()) return {kNaN, kNaN, kNaN, 0};
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {median_of(v), *lo, *hi, static_cast<int>(v.size())};
}

std::string spread_text(const Spread& s, double scale, int digits) {
  if (s.n <= 1) return fixed(scale * s.median, digits);
  return fixed(scale * s.median, digits) + " (" + fixed(scale * s.lo, digits) + "–" + fixed(scale * s.hi, digits) +
         " over " + std::to_string(s.n) + ")";
}

double gain(const Run& bd, const Run& other) {
  return static_cast<double>(bd.iterations) / std::max(1, other.iterations);
}

std::string its(const Run& r) { return std::to_string(r.iterations) + (r.converged ? "" : " (not converged)"); }

}  // namespace mm::report
