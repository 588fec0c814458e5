#pragma once
// The solver's Communicator for an mpi4py communicator, or this process alone.
#include <pybind11/pybind11.h>

#include <memory>

#include "solver/communicator.hpp"

namespace mm::py_api {

// comm: None (serial) or an mpi4py communicator (mpi4py.MPI.Comm, e.g.
// MPI.COMM_WORLD), reached through its Fortran handle (Comm.py2f), so that no
// mpi4py header is needed. The MPI handle is not owned: the caller keeps the
// Python object alive while the result is used. Collective for a communicator.
std::unique_ptr<Communicator> communicator_from(const pybind11::handle& comm);

}  // namespace mm::py_api
