#pragma once
// What the regime map (docs/regime.md) measured nearest to a study of
// docs/reproduction.md, for the verdicts of figures 4 and 6: the paper's
// studies run at one rate and speed, and the map says whether the gain they
// measure is the rule or an exception over the neighbouring regimes.
#include <string>

namespace mm::report {

struct RegimeQuery {
  std::string study;      // results folder of the map: regime_grid or regime_small_circles
  std::string polariser;  // the study's polariser
  double rate_hz = 0, speed_deg_s = 0;
  double fknee_hz = 0;
  std::string coarse_space = "a_posteriori";  // the coarse space the claim is about
};

// A sentence citing the map's point with the same polariser, the nearest
// f_knee, then the nearest rate and speed (in log), and the largest gain
// and the share of points at factor over the map's whole scan. When the map
// has not been run (results/<study>/ missing), a sentence that links
// docs/regime.md and says how to make its results.
std::string regime_citation(const std::string& results, const RegimeQuery& q, double factor);

}  // namespace mm::report
