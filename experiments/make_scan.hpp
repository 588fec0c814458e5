#pragma once
// The scan a ScanSpec describes.
#include "experiments/spec.hpp"
#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"

namespace mm::exp {

inline sim::Scan make_scan(const ScanSpec& s) {
  if (s.type == "grid") return sim::grid_scan(s.grid, s.polariser);
  return sim::circle_scan(s.circles, s.polariser);
}

}  // namespace mm::exp
