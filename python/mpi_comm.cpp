#include "python/mpi_comm.hpp"

#include <mpi.h>

#include "solver/mpi_communicator.hpp"

namespace mm::py_api {

namespace py = pybind11;

std::unique_ptr<Communicator> communicator_from(const py::handle& comm) {
  if (comm.is_none()) return std::make_unique<SerialCommunicator>();
  if (!py::hasattr(comm, "py2f") || !py::hasattr(comm, "Get_size"))
    throw py::type_error("comm: expected an mpi4py communicator (from mpi4py import MPI; comm=MPI.COMM_WORLD), got " +
                         py::repr(py::type::of(comm)).cast<std::string>());
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (!initialised || finalised) throw py::value_error("comm: MPI is not initialised (or already finalised)");
  const MPI_Comm handle = MPI_Comm_f2c(comm.attr("py2f")().cast<MPI_Fint>());
  if (handle == MPI_COMM_NULL) throw py::value_error("comm: the communicator is MPI.COMM_NULL");
  return std::make_unique<MpiCommunicator>(handle);
}

}  // namespace mm::py_api
