#pragma once
// Wall-clock helpers for the timings the solver and the runner report.
#include <chrono>

namespace mm {

// Seconds on the steady clock (an arbitrary origin: use differences).
inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Seconds elapsed since t0.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace mm
