// Entry point of build/bin/mapmaker; all logic lives in cli.cpp. MPI is
// initialised here, so the same binary runs alone or under mpirun.
#include <mpi.h>

#include <string>
#include <vector>

#include "experiments/cli.hpp"
#include "solver/mpi_communicator.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rc = 0;
  {
    const mm::MpiCommunicator comm(MPI_COMM_WORLD);
    rc = mm::exp::cli_main(std::vector<std::string>(argv + 1, argv + argc), comm);
  }
  MPI_Finalize();
  return rc;
}
