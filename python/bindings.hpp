#pragma once
// The parts of the module, each registered by its own file (module.cpp calls them).
#include <pybind11/pybind11.h>

namespace mm::py_api {

void bind_errors(pybind11::module_& m);       // module.cpp: the exception types
void bind_result(pybind11::module_& m);       // result_bindings.cpp: mapmaker.Result
void bind_solve(pybind11::module_& m);        // solve_bindings.cpp: solve, Solver, solve_export
void bind_experiments(pybind11::module_& m);  // experiment_bindings.cpp: simulate, run, interval_share
void bind_noise_fit(pybind11::module_& m);    // noise_fit_bindings.cpp: fit_noise

}  // namespace mm::py_api
