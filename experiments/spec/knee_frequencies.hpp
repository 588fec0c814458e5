#pragma once
// Which knee frequency of noise.fknee_hz each stationary interval takes
// (noise.fknee_cycle; docs/experiments.md, "noise").
#include <cstddef>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// The knee frequency of stationary interval `interval` (counted in the whole
// scan) of `run`:
//   interval: noise.fknee_hz[j mod L] for interval j;
//   circle_and_repetition: for circle scans with one interval per circle, the
//     pass of circle c in repetition r takes [(c + r) mod L]; it alternates
//     from circle to circle and from one repetition of a circle to the next,
//     as the paper's slow polariser does (section 5.1). Without repetitions
//     (r = 0), and for other scans, the same as `interval`.
double interval_fknee(const RunSpec& run, std::size_t interval);

}  // namespace mm::exp
