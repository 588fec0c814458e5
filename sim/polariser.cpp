#include "sim/polariser.hpp"

#include <numbers>
#include <stdexcept>

namespace mm::sim {

std::string to_string(Polariser p) {
  switch (p) {
    case Polariser::fast: return "fast";
    case Polariser::medium: return "medium";
    case Polariser::slow: return "slow";
    case Polariser::none: return "none";
    case Polariser::fixed: return "fixed";
  }
  return "?";
}

Polariser polariser_from_string(std::string_view s) {
  if (s == "fast") return Polariser::fast;
  if (s == "medium") return Polariser::medium;
  if (s == "slow") return Polariser::slow;
  if (s == "none") return Polariser::none;
  if (s == "fixed") return Polariser::fixed;
  throw std::invalid_argument("expected fast | medium | slow | none | fixed");
}

double polariser_angle(Polariser p, const TrackPosition& at) {
  constexpr double step = std::numbers::pi / 4;  // 45°
  const auto quarter = [](std::size_t n) { return static_cast<double>(n % 4); };
  switch (p) {
    case Polariser::fast: return step * quarter(at.along + at.retrace);
    case Polariser::medium: return step * quarter(at.first_segment + at.retrace);
    case Polariser::slow: return step * quarter(static_cast<std::size_t>(at.repetition));
    case Polariser::none:
    case Polariser::fixed: return 0.0;
  }
  return 0.0;
}

}  // namespace mm::sim
