#pragma once
// PCG's iterations seen from Python: a callable progress(iteration,
// rel_residual) after each one, and, on one process, Ctrl-C: a pending
// KeyboardInterrupt (or an exception the callable raises) stops the solve
// and is raised by it. Under MPI the signal check is off (a process that
// stopped alone would leave the others in a reduction); the callable is
// called on every process and must not raise.
#include <pybind11/pybind11.h>

#include "solver/pcg.hpp"

namespace mm::py_api {

class PythonProgress final : public IterationObserver {
 public:
  // progress: None or a callable; check_signals: whether Ctrl-C may stop the solve.
  PythonProgress(pybind11::object progress, bool check_signals)
      : progress_(std::move(progress)), check_signals_(check_signals) {}
  // Called with the GIL released (the solve runs without it); takes it back.
  void on_iteration(int iteration, double rel_residual) override;

 private:
  pybind11::object progress_;
  bool check_signals_;
};

}  // namespace mm::py_api
