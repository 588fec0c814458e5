#pragma once
// The keyword options of solve(), Solver() and solve_export(): the keys of an
// experiment's solver section (docs/experiments.md, "solver"), read by the
// experiment parser itself, so that a bad option is refused as in a YAML file:
//   solve(): solver.preconditioner: expected none | bd | two_level, got "bj2"
#include <pybind11/pybind11.h>

#include <string>

#include "experiments/spec/spec.hpp"

namespace mm::py_api {

// options: the solver keys. caller: names the call in messages ("solve()").
// input_dir: non-empty for solve_export, whose manifest is read and checked
// (with the rules of input.dir: a posteriori refused, lambda_t from the manifest).
// Returns the one run the options describe.
exp::RunSpec run_from_options(const pybind11::dict& options, const std::string& caller,
                              const std::string& input_dir = "");

// The options the Python interface reads itself, taken out of options
// before they are parsed: pop(options, "key") or None.
pybind11::object pop_option(pybind11::dict& options, const char* key);

}  // namespace mm::py_api
