#pragma once
// A detector of a focal plane: where it looks relative to the boresight and
// the polariser angle it adds to the schedule's (docs/experiments.md,
// "scan.detectors"). Every scan generator takes one and produces that
// detector's samples; a scan with several detectors is their samples one
// detector after another (experiments/run/make_scan.hpp).
#include <healpix_cxx/vec3.h>

namespace mm::sim {

struct Detector {
  // The offset from the boresight, degrees, in the frame the scan carries
  // with the boresight: for the grid (a telescope that does not turn with
  // its scan) x points east and y north; for circles (a spinning focal
  // plane) x points along the motion and y to its left.
  double offset_x_deg = 0.0;
  double offset_y_deg = 0.0;
  double psi_deg = 0.0;  // added to the polariser schedule's angle φ_t

  bool at_boresight() const { return offset_x_deg == 0.0 && offset_y_deg == 0.0; }
};

// The unit vector the detector sees while the boresight points at `b`, with
// the frame's axes `x` and `y` (b, x, y orthonormal): b turned by the
// offset's length ρ towards the offset's direction in the tangent plane,
// cos ρ b + sin ρ (x cos β + y sin β). The boresight itself is returned
// unchanged.
vec3 detector_direction(const Detector& d, const vec3& b, const vec3& x, const vec3& y);

// φ_t + ψ_d in radians. The angle is not transported from the boresight to
// the detector's position on the sky: an error of order ρ² for an offset ρ,
// far below a pixel's worth of angle for offsets of a few degrees.
double detector_psi(const Detector& d, double schedule_psi_rad);

}  // namespace mm::sim
