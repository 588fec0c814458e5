#include "sim/detector.hpp"

#include <cmath>
#include <numbers>

namespace mm::sim {

namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

vec3 detector_direction(const Detector& d, const vec3& b, const vec3& x, const vec3& y) {
  if (d.at_boresight()) return b;
  const double rho = std::hypot(d.offset_x_deg, d.offset_y_deg) * deg;
  const double beta = std::atan2(d.offset_y_deg, d.offset_x_deg);
  return b * std::cos(rho) + (x * std::cos(beta) + y * std::sin(beta)) * std::sin(rho);
}

double detector_psi(const Detector& d, double schedule_psi_rad) { return schedule_psi_rad + d.psi_deg * deg; }

}  // namespace mm::sim
