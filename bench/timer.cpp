#include "bench/timer.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>

namespace mm::bench {

Timing time_median(const std::function<void()>& f, int repeats) {
  f();
  repeats = std::max(1, repeats);
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(repeats));
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double least = *std::min_element(t.begin(), t.end());
  return {median(std::move(t)), least, repeats};
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;  // Linux reports KiB
}

}  // namespace mm::bench
