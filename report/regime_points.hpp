#pragma once
// The points of a regime study (experiments/regime/*.yaml, docs/regime.md):
// the runs of one scan and noise grouped into a point, with the physical
// variables that may govern the gain and each two-level preconditioner's
// gain over M_BD there.
#include <map>
#include <string>
#include <vector>

namespace mm::report {

// One two-level run against the M_BD run of its point.
struct Outcome {
  std::string coarse_space;  // a_priori, a_posteriori (Arnoldi) or a_posteriori_cg (from a first PCG solve)
  int dim_z = 0;             // 0: no Ritz value below ε_tol, the run fell back to M_BD
  double level = 0;          // the residual both reached, at which they are compared (the tolerance when both converged)
  int bd_iterations = 0;     // iterations M_BD took to reach level
  int iterations = 0;        // iterations this run took to reach level
  double iteration_gain = 0; // bd_iterations / iterations
  // Time to reach level, the set-up included (M_BD's blocks, and for the
  // two-level ones Z, A Z, E and the prior solve): setup_s + iter_s × iterations.
  double bd_time_s = 0, time_s = 0;
  double time_gain = 0;      // bd_time_s / time_s
  // Right-hand sides on the same A after which the set-up has paid for itself
  // (the Monte-Carlo case, where Z is built once): the extra set-up over the
  // time saved per solve. ≤ 1 pays at once; infinite when no time is saved.
  double break_even_solves = 0;
};

struct RegimePoint {
  std::string polariser;
  double rate_hz = 0, speed_deg_s = 0, fknee_hz = 0, samples = 0;
  double samples_per_crossing = 0;  // s = θ_pix · rate / speed
  double knee_pixels = 0;           // speed / (f_knee · θ_pix): pixels crossed in one knee period
  double knee_samples = 0;          // rate / f_knee: samples in one knee period
  int bd_iterations = 0;
  bool bd_converged = false;
  std::map<std::string, Outcome> outcomes;  // by coarse space
};

struct RegimeStudy {
  std::string dir, name, scan;  // results folder, its spec's name, runs.tsv's scan column
  int nside = 0;
  double pixel_deg = 0;          // θ_pix = √(4π / 12 nside²), in degrees
  std::vector<RegimePoint> points;
};

// Reads dir/runs.tsv, dir/history.tsv and dir/spec.yaml. Runs are grouped by
// their label without its solver part; the sampling rate, scan speed and nside
// come from the label's swept keys, else from the spec. Throws
// std::runtime_error naming the file when something is missing.
RegimeStudy read_regime_study(const std::string& dir);

// The coarse spaces of a regime study, in the order they are shown.
inline const std::vector<std::string> kRegimeCoarseSpaces = {"a_priori", "a_posteriori", "a_posteriori_cg"};
// "a priori", "a posteriori (Arnoldi)", "a posteriori (first PCG)".
std::string coarse_space_title(const std::string& coarse_space);

}  // namespace mm::report
