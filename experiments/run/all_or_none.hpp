#pragma once
// Under MPI a check can fail on some processes only (a NaN in one process's
// share): the others would go on into the next reduction and wait for ever.
// all_or_none runs such a step, then makes every process agree: if any
// failed, each failing process raises its own error and the others a
// DataError that names the first failing process.
#include <functional>

#include "solver/communicator.hpp"

namespace mm::py_api {

// Collective. step: this process's part, which may throw.
void all_or_none(const Communicator& comm, const std::function<void()>& step);

}  // namespace mm::py_api
