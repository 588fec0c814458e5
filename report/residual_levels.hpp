#pragma once
// What a convergence history says beyond its iteration count, for runs that
// stop before the tolerance (the paper-size profile): when each residual level
// was first reached, and the longest plateau (docs/reproduction.md).
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace mm::report {

// history.tsv of a study: run id → relative residual at iterations 0, 1, ….
std::map<int, std::vector<double>> read_histories(const std::string& path);

// The first iteration whose residual is at or below level; -1 if none.
int first_below(const std::vector<double>& residuals, double level);

// The longest stretch of iterations over which the residual fell by less than
// a factor of 2 from its value at the stretch's start.
struct Plateau {
  int start = 0;       // iteration where it begins
  int length = 0;      // iterations it lasts
  double level = 0;    // the residual at its start
  bool open = false;   // the run stopped while still on it
};
Plateau longest_plateau(const std::vector<double>& residuals);
// "1.4e-04 from iteration 650 for 440 iterations" (", still on it at the stop" when open).
std::string describe(const Plateau& p);

// The residual levels the profile compares at, from 1e-3 down to 1e-6.
inline const std::vector<double> kLevels = {1e-3, 1e-4, 1e-5, 1e-6};
// The deepest level of kLevels that every one of the histories reached; 0 if none.
double deepest_common_level(const std::vector<const std::vector<double>*>& histories);

// "1e-5".
std::string level_text(double level);

// The iteration gain of other over bd at the deepest level both reached, with
// that level: what a gain means when a run stops before the tolerance.
struct LevelGain {
  double level = 0;                                    // 0: no common level
  double factor = std::numeric_limits<double>::quiet_NaN();
  int bd_its = 0, other_its = 0;
};
LevelGain gain_at_common_level(const std::vector<double>& bd, const std::vector<double>& other);
// "2.50× at 1e-5 (2500 / 1000)", or "no common level reached".
std::string gain_text(const LevelGain& g);

}  // namespace mm::report
