#include "report/residual_levels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/section.hpp"
#include "report/tsv_reader.hpp"

namespace mm::report {

std::map<int, std::vector<double>> read_histories(const std::string& path) {
  const Table t = Table::read(path);
  std::map<int, std::vector<double>> out;
  for (std::size_t r = 0; r < t.size(); ++r)
    out[static_cast<int>(t.number(r, "run"))].push_back(t.number(r, "rel_residual"));
  return out;
}

int first_below(const std::vector<double>& residuals, double level) {
  for (std::size_t i = 0; i < residuals.size(); ++i)
    if (residuals[i] <= level) return static_cast<int>(i);
  return -1;
}

Plateau longest_plateau(const std::vector<double>& residuals) {
  Plateau best;
  const int n = static_cast<int>(residuals.size());
  // For each start, the first later iteration below half its residual. The
  // scan from the best start so far is bounded by n, so this is O(n²) at
  // worst, a few million steps for the profile's 2500 iterations.
  for (int i = 0; i < n; ++i) {
    int j = i + 1;
    while (j < n && residuals[static_cast<std::size_t>(j)] >= 0.5 * residuals[static_cast<std::size_t>(i)]) ++j;
    const bool open = j >= n;
    const int length = (open ? n - 1 : j) - i;
    if (length > best.length) best = {i, length, residuals[static_cast<std::size_t>(i)], open};
  }
  return best;
}

std::string describe(const Plateau& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.1e from iteration %d for %d iterations%s", p.level, p.start, p.length,
                p.open ? ", still on it at the stop" : "");
  return buf;
}

double deepest_common_level(const std::vector<const std::vector<double>*>& histories) {
  double deepest = 0;
  for (double level : kLevels) {
    bool all = !histories.empty();
    for (const auto* h : histories) all = all && first_below(*h, level) >= 0;
    if (all) deepest = level;
  }
  return deepest;
}

std::string level_text(double level) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "1e%d", static_cast<int>(std::lround(std::log10(level))));
  return buf;
}

LevelGain gain_at_common_level(const std::vector<double>& bd, const std::vector<double>& other) {
  LevelGain g;
  g.level = deepest_common_level({&bd, &other});
  if (g.level <= 0) return g;
  g.bd_its = first_below(bd, g.level);
  g.other_its = first_below(other, g.level);
  g.factor = static_cast<double>(g.bd_its) / std::max(1, g.other_its);
  return g;
}

std::string gain_text(const LevelGain& g) {
  if (std::isnan(g.factor)) return "no common level reached";
  return ratio(g.factor) + " at " + level_text(g.level) + " (" + std::to_string(g.bd_its) + " / " +
         std::to_string(g.other_its) + ")";
}

}  // namespace mm::report
