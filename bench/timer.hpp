#pragma once
// Timing with medians: these machines are noisy, so every figure is the median
// of several repetitions, each long enough to dwarf the clock's resolution.
#include <functional>
#include <vector>

namespace mm::bench {

struct Timing {
  double median_s = 0;  // per call
  double min_s = 0;
  int repeats = 0;
};

// Calls f once to warm up, then `repeats` times, and returns the median duration.
Timing time_median(const std::function<void()>& f, int repeats);

// The median of values (the upper one of an even count, as time_median's).
double median(std::vector<double> values);

// Peak resident set size of this process so far, bytes.
double peak_rss_bytes();

}  // namespace mm::bench
