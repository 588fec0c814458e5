#pragma once
// One section of docs/reproduction.md: a study of the paper (docs/method.md,
// "The paper's studies"), its plots, the paper's claims beside what was measured here,
// and a verdict with its reason.
#include <limits>
#include <string>
#include <vector>

namespace mm::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class Verdict { reproduced, partly, not_reproduced, not_run };
std::string to_string(Verdict v);

struct Claim {
  std::string paper;     // the claim, in the paper's terms
  std::string measured;  // the value measured here, with its configuration (the scaled profile)
  Verdict verdict = Verdict::not_run;
  std::string reason;    // why it differs, with the evidence (empty when reproduced)
  // The same at the paper's size (scripts/reproduce.sh --paper-size), empty
  // when that profile was not run; when set, verdict and reason are its.
  std::string paper_size = {};
  // Where the verdict was taken, for the summary table: "scaled" when empty,
  // else e.g. "paper size, 3.0°/s, fast, K = 32, at 1e-6".
  std::string basis = {};
};

struct Section {
  std::string heading;             // "Table 1", "Figure 3", …
  std::string what;                // what the study shows
  std::string experiment;          // the YAML file(s) it runs
  std::string configuration;       // sizes and parameters used here, against the paper's
  std::vector<std::string> plots;  // PNG paths, relative to the results folder
  std::vector<std::string> tables; // extra markdown tables (measured values)
  std::vector<Claim> claims;
  std::string missing;             // non-empty: the study's results were not found
  // A section without claims: what the summary table says of it, or nothing
  // when it is not a study (the method differences, the advice).
  std::string no_claim = "no claim (inputs)";
  bool in_summary = true;
};

// "Up to X×" claims: reproduced when the measured factor reaches 80 % of the
// paper's, partly when it is a real gain (≥ 1.2×) but smaller, else not.
Verdict factor_verdict(double measured, double paper);

// Figures 8–9's "with the set-up counted: a posteriori ~2×, a priori > 1×":
// the rule kSetupRule states.
Verdict setup_verdict(double a_posteriori, double a_priori);
extern const char* const kSetupRule;

// Markdown helpers.
std::string md_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
std::string fixed(double v, int digits);  // "%.<digits>f", "–" for NaN
std::string ratio(double v);              // "2.31×"
std::string sci(double v);                // "%.3g", "–" for NaN

}  // namespace mm::report
