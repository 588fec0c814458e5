#include "plots/map_colours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mm::plots {

std::string palette_command(Palette palette) {
  // Control points chosen for this suite: lightness falls symmetrically from
  // the centre of the diverging map and rises monotonically along the sequential one.
  if (palette == Palette::diverging)
    return "set palette defined (0 '#1b2a66', 0.16 '#2d5ca8', 0.34 '#7fb0dc', 0.5 '#f3efe6', 0.66 '#f0a460', "
           "0.84 '#c4472d', 1 '#641220')\n";
  return "set palette defined (0 '#2a0e46', 0.2 '#3b3d88', 0.4 '#2d6d8e', 0.6 '#23a07f', 0.8 '#79cc50', "
         "1 '#f4e22e')\n";
}

namespace {
// Multiples of step within [lo, hi].
std::vector<double> multiples(double lo, double hi, double step) {
  std::vector<double> t;
  const double span = hi - lo;
  for (auto k = static_cast<long long>(std::ceil(lo / step - 1e-9)); static_cast<double>(k) * step <= hi + 1e-9 * span; ++k)
    t.push_back(static_cast<double>(k) * step);
  return t;
}

// The smallest round step (1, 2, 2.5, 5 × 10^k) that gives at most max_ticks ticks.
std::vector<double> linear_ticks(double lo, double hi, std::size_t max_ticks) {
  const double decade = std::pow(10.0, std::floor(std::log10((hi - lo) / 20)));
  for (double d = decade;; d *= 10)
    for (double m : {1.0, 2.0, 2.5, 5.0})
      if (auto t = multiples(lo, hi, m * d); t.size() <= max_ticks) return t;
}

std::vector<double> log_ticks(double lo, double hi, const std::vector<double>& mantissas) {
  std::vector<double> t;
  for (int k = static_cast<int>(std::floor(std::log10(lo))); k <= static_cast<int>(std::ceil(std::log10(hi))); ++k)
    for (double m : mantissas) {
      const double v = m * std::pow(10.0, k);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
    }
  return t;
}
}  // namespace

std::vector<double> colourbar_ticks(double lo, double hi, bool log_scale, std::size_t max_ticks) {
  if (!(hi > lo)) return {lo};
  max_ticks = std::max<std::size_t>(max_ticks, 2);
  if (!log_scale) return linear_ticks(lo, hi, max_ticks);
  std::vector<double> fitting;  // the densest set so far within max_ticks
  for (const auto& m : {std::vector<double>{1}, {1, 2, 5}, {1, 2, 3, 5}, {1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    auto t = log_ticks(lo, hi, m);
    if (t.size() > max_ticks) break;
    fitting = t;
    if (t.size() >= std::min<std::size_t>(4, max_ticks)) return t;
  }
  if (fitting.size() >= 2) return fitting;
  return linear_ticks(lo, hi, max_ticks);  // a narrow range: round numbers on the log axis
}

std::string cbtics_command(const std::vector<double>& ticks) {
  std::ostringstream s;
  s << "set cbtics (";
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    char label[32];
    std::snprintf(label, sizeof label, "%g", ticks[k]);
    s << (k ? ", " : "") << "'" << label << "' " << ticks[k];
  }
  s << ")\n";
  return s.str();
}

}  // namespace mm::plots
