#pragma once
// Progress of a long run on a terminal: "[run 2/4] iter 123  rel.res 1.2e-05",
// redrawn in place at most ten times a second. Silent when stderr is not a terminal.
#include <chrono>
#include <string>

#include "solver/pcg.hpp"

namespace mm::exp {

class ProgressLine final : public IterationObserver {
 public:
  ProgressLine(bool enabled, int run, int runs, std::string label);
  ~ProgressLine() override;
  void on_iteration(int iteration, double rel_residual) override;

 private:
  bool enabled_;
  int run_, runs_;
  std::string label_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace mm::exp
