#include "report/runs.hpp"

#include <algorithm>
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
    out.push_back(x);
  }
  return out;
}

std::map<int, std::map<std::string, Run>> by_processes(const std::vector<Run>& runs) {
  std::map<int, std::map<std::string, Run>> out;
  for (const Run& r : runs)
    if (!out[r.processes].count(r.kind())) out[r.processes][r.kind()] = r;
  return out;
}

double gain(const Run& bd, const Run& other) {
  return static_cast<double>(bd.iterations) / std::max(1, other.iterations);
}

std::string its(const Run& r) { return std::to_string(r.iterations) + (r.converged ? "" : " (not converged)"); }

}  // namespace mm::report
