#pragma once
// solve_export(): an export directory (docs/data_format.md) solved as
// `mapmaker run` solves an experiment with input: {dir: DIR}: the manifest
// read and checked by the import (experiments/io/problem_import.hpp), each
// process reading its share of the intervals.
#include <pybind11/pybind11.h>

#include <string>

#include "python/result_bindings.hpp"

namespace mm::py_api {

// options: the solver keys. comm: None or an mpi4py communicator. progress:
// None or a callable(iteration, rel_residual) (progress_observer.hpp). Collective.
Result solve_export(const std::string& dir, pybind11::object comm, const pybind11::dict& options,
                    const pybind11::object& progress);

}  // namespace mm::py_api
