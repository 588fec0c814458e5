#pragma once
// The steps every Python solve shares: the solver options resolved as the CLI
// resolves them, and the data checks made collective (under MPI a check that
// fails on one process only must stop every process, not leave the others
// waiting in a reduction: experiments/run/all_or_none.hpp).
#include <pybind11/pybind11.h>

#include <vector>

#include "experiments/run/problem.hpp"
#include "experiments/spec/spec.hpp"
#include "python/array_views.hpp"
#include "solver/communicator.hpp"

namespace mm::py_api {

// The run's solver section, threads: auto (0) resolved for this process.
exp::SolverSpec solver_spec(const exp::RunSpec& run, const Communicator& comm);

// A TOD of this share (n_samples = interval_begin.back()), dtype, shape and
// values checked as the CLI checks d. where: the share's place in the whole. Collective.
RealArray checked_tod(const pybind11::handle& obj, const char* name, const std::vector<std::size_t>& interval_begin,
                      const exp::SampleOrigin& where, const Communicator& comm);

// The data checks of assemble_problem (validate_problem.hpp), made collective
// first: assemble_problem meets them on each process alone. Collective.
void validate_collectively(const exp::TimeDomain& td, const Communicator& comm);

}  // namespace mm::py_api
