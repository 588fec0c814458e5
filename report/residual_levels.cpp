#include "report/residual_levels.hpp"

#include <cstdio>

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

}  // namespace mm::report
