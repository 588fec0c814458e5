#pragma once
// Polariser schedules φ_t (paper section 4.1.2; docs/method.md, "Polariser schedules").
#include <cstddef>
#include <string>
#include <string_view>

namespace mm::sim {

enum class Polariser {
  fast,    // +45° every sample
  medium,  // +45° after each revolution of a circle, or each line (change of scan direction) of the grid
  slow,    // the whole scan repeated 4 times, +45° after each repetition
  none,    // total intensity only: no polarisation sensitivity
  fixed,   // polarised, not modulated: each detector at its own angle (scan.detectors' psi_deg) throughout
};

std::string to_string(Polariser p);
// Throws std::invalid_argument listing the accepted names.
Polariser polariser_from_string(std::string_view s);

// Repetitions of the whole scan the schedule implies (4 for slow, else 1).
inline int scan_repetitions(Polariser p) { return p == Polariser::slow ? 4 : 1; }

// Where a sample lies in the scan, as the schedules need it. A track is a path
// the scan traces more than once: one circle (each revolution traces it again),
// or one line of the grid in one orientation (each second pass traces it again).
struct TrackPosition {
  std::size_t along = 0;          // samples since the start of this trace of the track
  std::size_t first_segment = 0;  // segments (revolutions, lines) before the track's first trace
  std::size_t retrace = 0;        // traces of this track before this one, within the repetition
  int repetition = 0;             // repetition of the whole scan (slow)
};

// Angle in radians of a sample at the given position. The schedules step as
// the paper's do within a trace (fast: +45° per sample; medium: +45° per
// segment), and each retrace of a track starts one 45° step on from the trace
// before: so the same sky position is never seen at one angle only, whatever
// the number of samples per revolution or of lines (the paper's literal
// counters alias when those are multiples of 4; docs/method.md, "Polariser
// schedules").
double polariser_angle(Polariser p, const TrackPosition& at);

}  // namespace mm::sim
