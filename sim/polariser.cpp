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
  }
  return "?";
}

Polariser polariser_from_string(std::string_view s) {
  if (s == "fast") return Polariser::fast;
  if (s == "medium") return Polariser::medium;
  if (s == "slow") return Polariser::slow;
  if (s == "none") return Polariser::none;
  throw std::invalid_argument("expected fast | medium | slow | none");
}

double polariser_angle(Polariser p, std::size_t t, std::size_t segment, int repetition) {
  constexpr double step = std::numbers::pi / 4;  // 45°
  switch (p) {
    case Polariser::fast: return step * static_cast<double>(t % 4);
    case Polariser::medium: return step * static_cast<double>(segment % 4);
    case Polariser::slow: return step * static_cast<double>(repetition % 4);
    case Polariser::none: return 0.0;
  }
  return 0.0;
}

}  // namespace mm::sim
