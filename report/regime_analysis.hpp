#pragma once
// What the regime map says (docs/regime.md): which physical variable governs
// the gain of a two-level preconditioner, and where the paper's factors hold.
#include <string>
#include <utility>
#include <vector>

#include "report/regime_points.hpp"

namespace mm::report {

// The candidate variables, as RegimePoint fields: samples_per_crossing,
// knee_pixels, knee_samples, fknee_hz.
inline const std::vector<std::string> kRegimeVariables = {"samples_per_crossing", "knee_pixels", "knee_samples",
                                                          "fknee_hz"};
double variable_value(const RegimePoint& p, const std::string& variable);
std::string variable_title(const std::string& variable);  // "samples per crossing s", …

// The iteration gain (or the time gain) of coarse_space at p; NaN when not run
// or when the two runs reached no common residual level.
double point_gain(const RegimePoint& p, const std::string& coarse_space, bool time);

// How much of the spread of log(gain) one variable explains: R² of a least-squares
// quadratic in log(variable), over the points of one polariser (all when
// polariser is empty). NaN with fewer than 4 points or no spread.
double explained_fraction(const std::vector<RegimePoint>& points, const std::string& polariser,
                          const std::string& coarse_space, const std::string& variable, bool time);

// Points at the same samples per crossing (within 1 %), polariser and f_knee
// but with different (rate, speed): the largest over the smallest gain of each
// such pair, against the same ratio along samples per crossing at fixed speed.
struct EqualCrossingTest {
  int pairs = 0;
  double median_pair_ratio = 0;   // median over pairs of max / min gain at equal s
  double median_along_s = 0;      // median over (polariser, f_knee) of max / min gain over the rate series
};
EqualCrossingTest equal_crossing_test(const std::vector<RegimePoint>& points, const std::string& coarse_space);

// The points where coarse_space reaches at least factor (iterations).
std::vector<const RegimePoint*> points_reaching(const std::vector<RegimePoint>& points,
                                                const std::string& coarse_space, double factor);

// The median, the mean of the middle two for an even count; NaN when empty.
double median(std::vector<double> v);

// The value of field most points share, and how many share it: the fixed
// speed of the rate series, the fixed rate of the speed series.
std::pair<double, int> modal(const std::vector<RegimePoint>& points, double RegimePoint::*field);

// Least-squares quadratic y ≈ a + b x + c x², R² of the fit (exposed for its test).
double quadratic_r2(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace mm::report
