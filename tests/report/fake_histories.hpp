#pragma once
// Convergence histories with a known shape for the report's tests: the
// iteration at which each residual level is crossed follows from the rate.
#include <cmath>
#include <vector>

namespace mm::report::test {

// Residual 10^(−i / per_decade) for n + 1 iterations: level 10^−k is first
// reached at iteration k · per_decade.
inline std::vector<double> geometric(int n, double per_decade) {
  std::vector<double> h;
  for (int i = 0; i <= n; ++i) h.push_back(std::pow(10.0, -i / per_decade));
  return h;
}

}  // namespace mm::report::test
