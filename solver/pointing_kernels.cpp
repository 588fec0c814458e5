#include "solver/pointing_kernels.hpp"

#include <algorithm>

#include "solver/pointing_avx512.hpp"

namespace mm {

void depoint_runs(const TabledRuns& p, const double* map, std::size_t begin, std::size_t end, double* out) {
  if (begin >= end) return;
  if (p.pairs <= avx512::kMaxPairs && avx512::available()) return avx512::depoint_runs(p, map, begin, end, out);
  const uint32_t* start = p.runs->starts();
  for (std::size_t r = p.runs->run_of(begin); start[r] < end; ++r) {
    const std::size_t t0 = std::max<std::size_t>(start[r], begin), t1 = std::min<std::size_t>(start[r + 1], end);
    const double* mp = p.map_values(map, r);
    const double m0 = mp[0], m1 = mp[1], m2 = mp[2];
    for (std::size_t t = t0; t < t1; ++t) {
      const double* w = p.table + 2 * std::size_t{p.pair[t]};
      out[t - begin] = m0 + w[0] * m1 + w[1] * m2;
    }
  }
}

void point_add_runs(const TabledRuns& p, const double* tod, std::size_t begin, std::size_t end, double* map) {
  if (begin >= end) return;
  if (p.pairs <= avx512::kMaxPairs && avx512::available()) return avx512::point_add_runs(p, tod, begin, end, map);
  const uint32_t* start = p.runs->starts();
  const int32_t* pixel = p.runs->pixels();
  for (std::size_t r = p.runs->run_of(begin); start[r] < end; ++r) {
    const std::size_t t0 = std::max<std::size_t>(start[r], begin), t1 = std::min<std::size_t>(start[r + 1], end);
    double a0 = 0.0, a1 = 0.0, a2 = 0.0;
    for (std::size_t t = t0; t < t1; ++t) {
      const double y = tod[t - begin];
      const double* w = p.table + 2 * std::size_t{p.pair[t]};
      a0 += y;
      a1 += w[0] * y;
      a2 += w[1] * y;
    }
    if (pixel[r] < 0) continue;
    double* mp = map + 3 * static_cast<std::ptrdiff_t>(pixel[r]);
    mp[0] += a0;
    mp[1] += a1;
    mp[2] += a2;
  }
}

}  // namespace mm
