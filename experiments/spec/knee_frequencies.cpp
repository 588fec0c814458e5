#include "experiments/spec/knee_frequencies.hpp"

namespace mm::exp {

double interval_fknee(const RunSpec& run, std::size_t interval) {
  const auto& list = run.noise.fknee_list;
  std::size_t position = interval;
  const auto& c = run.scan.circles;
  if (run.noise.fknee_cycle == FkneeCycle::circle_and_repetition && run.scan.type != "grid" &&
      c.interval_per_circle && c.circles > 0) {
    // Intervals are passes, repetition-major (sim/circle_scan.cpp).
    const auto circles = static_cast<std::size_t>(c.circles);
    position = interval % circles + interval / circles;
  }
  return list[position % list.size()];
}

}  // namespace mm::exp
