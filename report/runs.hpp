#pragma once
// The rows of a study's runs.tsv, typed: the columns the report reads.
#include <map>
#include <string>
#include <vector>

namespace mm::report {

struct Run {
  int run = 0;
  std::string scan, polariser, preconditioner, coarse_space, label;
  std::string fknee;  // as written: "1", or "0.5,1" for knee frequencies alternating over the intervals
  int dim_z = 0, intervals = 0, lambda_t = 0, iterations = 0, processes = 1;
  int repeat = 1;  // scaling.tsv: which measurement of the same run (scripts/scaling.sh --repeats)
  bool converged = false;
  double fknee_hz = 0, samples = 0, map_err_i_uk = 0, map_err_qu_uk = 0;
  double setup_s = 0, coarse_setup_s = 0, solve_s = 0, iter_s = 0;
  double depoint_ms = 0, noise_ms = 0, point_ms = 0, reduce_ms = 0, precond_ms = 0;
  std::string spec_hash;       // the run's identity (journal key); empty in tables written before the column
  std::string ritz_values;     // as written: the smallest eight, comma-separated, "-" for none
  std::string ritz_residuals;  // their residuals ‖M A z − θ z‖, as written
  double setup_a_products = 0; // A-products of the coarse set-up (the Arnoldi steps, for a posteriori)
  double eps_tol = 0;          // a posteriori: the Ritz values kept are below it (NaN where not recorded)
  double peak_rss_mib = 0, estimate_mib = 0;  // NaN in tables written before these columns
  // The regime and provenance columns: NaN and "" in tables written before them.
  double sample_rate_hz = 0, scan_speed_deg_s = 0;
  std::string layout, commit;

  // "bd", "none", "a_priori" or "a_posteriori" (either Ritz source).
  std::string kind() const;
  // "M_BD", "a priori", "a posteriori".
  std::string kind_title() const;
  // kind(), with the a posteriori space from a prior PCG solve apart:
  // "a_posteriori" (Arnoldi, or restarted) or "a_posteriori_cg".
  std::string route() const;
  // "M_BD", "a priori", "a posteriori (Arnoldi)", "a posteriori (prior PCG)",
  // "a posteriori (restarted)".
  std::string route_title() const;
};

// path: a runs.tsv (or scaling.tsv, whose first column is the process count).
std::vector<Run> read_runs(const std::string& path);

// The first run of each kind (Run::kind) at each process count.
std::map<int, std::map<std::string, Run>> by_processes(const std::vector<Run>& runs);

// Every repeat of each kind at each process count, in table order.
std::map<int, std::map<std::string, std::vector<Run>>> repeats_by_processes(const std::vector<Run>& runs);

// The median: the middle value, or the mean of the two middle ones for an
// even count; NaN for none.
double median_of(std::vector<double> values);

// The median of a measurement over repeats, with its range: what a timing
// on a shared machine can be quoted as.
struct Spread {
  double median = 0, lo = 0, hi = 0;
  int n = 0;
};
Spread spread_of(const std::vector<Run>& repeats, double Run::*field);
// "171 (165–180 over 3)", scaled by `scale` with `digits` decimals; "171" for one measurement.
std::string spread_text(const Spread& s, double scale, int digits);

// Iterations of bd over those of other (the paper's "× fewer iterations").
double gain(const Run& bd, const Run& other);
// "289", or "1000 (not converged)".
std::string its(const Run& r);

}  // namespace mm::report
