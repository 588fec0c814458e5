#include "python/progress_observer.hpp"

namespace mm::py_api {

namespace py = pybind11;

void PythonProgress::on_iteration(int iteration, double rel_residual) {
  if (progress_.is_none() && !check_signals_) return;
  py::gil_scoped_acquire gil;
  if (check_signals_ && PyErr_CheckSignals() != 0) throw py::error_already_set();
  if (!progress_.is_none()) progress_(iteration, rel_residual);
}

}  // namespace mm::py_api
