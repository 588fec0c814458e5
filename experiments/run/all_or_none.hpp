#pragma once
// Under MPI a check can fail on some processes only (a NaN in one process's
// share, an unreadable block of its file): the others would go on into the
// next reduction and wait for ever. These run such a step, then make every
// process agree before anything else is reduced.
#include <functional>

#include "experiments/run/validate_problem.hpp"
#include "solver/communicator.hpp"

namespace mm::exp {

// Collective. step: this process's part, which may throw. If it threw on any
// process, each failing process raises its own error and the others a
// DataError that names the first failing process (the Python module's
// contract: each process says what it saw).
void all_or_none(const Communicator& comm, const std::function<void()>& step);

// Thrown by all_fail_alike on every process: the same message everywhere.
struct CollectiveFailure : DataError {
  using DataError::DataError;
};

// Collective. As all_or_none, but when step threw on any process, every
// process throws the same CollectiveFailure, with the message of the lowest
// failing process (alone: the step's own exception). A caller can then record
// the failure and go on on every process alike, so that the outcome does not
// depend on the process count (the CLI's sweep does).
void all_fail_alike(const Communicator& comm, const std::function<void()>& step);

}  // namespace mm::exp
