#pragma once
// Progress of a long solve. On a terminal: "[run 2/4] iter 123  rel.res 1.2e-05",
// redrawn in place at most ten times a second. In a log (stderr redirected,
// a batch job): one line at most every 30 s, the first after 30 s, with the
// run k/n, the iteration, the residual, the time elapsed and an estimate of
// the time left from the residual's rate of decrease since the line before.
#include <chrono>
#include <string>

#include "solver/pcg.hpp"

namespace mm::exp {

enum class ProgressMode { off, terminal, log };

class ProgressLine final : public IterationObserver {
 public:
  // tolerance, max_iterations: the solve's stop, for the estimate of the time left.
  ProgressLine(ProgressMode mode, int run, int runs, std::string label, double tolerance = 0, int max_iterations = 0);
  ~ProgressLine() override;
  void on_iteration(int iteration, double rel_residual) override;

  // Seconds between two log lines: 30, or MAPMAKER_PROGRESS_PERIOD_S when set
  // (for tests, which cannot wait 30 s).
  static double log_period_s();

 private:
  ProgressMode mode_;
  int run_, runs_;
  std::string label_;
  double tolerance_;
  int max_iterations_;
  std::chrono::steady_clock::time_point start_, last_{};
  // The previous log line's iteration, residual and elapsed seconds: the window of the estimate.
  int logged_iteration_ = 0;
  double logged_residual_ = 0, logged_elapsed_ = 0;
};

}  // namespace mm::exp
