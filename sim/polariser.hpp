#pragma once
// Polariser schedules φ_t (paper section 4.1.2; docs/method.md, "Polariser schedules").
#include <string>
#include <string_view>

namespace mm::sim {

enum class Polariser {
  fast,    // +45° every sample
  medium,  // +45° after each revolution of a circle, or each line (change of scan direction) of the grid
  slow,    // the whole scan repeated 4 times, +45° after each repetition
  none,    // total intensity only: no polarisation sensitivity
};

std::string to_string(Polariser p);
// Throws std::invalid_argument listing the accepted names.
Polariser polariser_from_string(std::string_view s);

// Repetitions of the whole scan the schedule implies (4 for slow, else 1).
inline int scan_repetitions(Polariser p) { return p == Polariser::slow ? 4 : 1; }

// Angle in radians of sample t (whole-scan index), which lies on scan segment
// `segment` (a circle, or a grid line) of repetition `repetition`.
double polariser_angle(Polariser p, std::size_t t, std::size_t segment, int repetition);

}  // namespace mm::sim
