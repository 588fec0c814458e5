// Entry point of build/bin/mapmaker; all logic lives in cli.cpp. MPI is
// initialised here, so the same binary runs alone or under mpirun.
#include <mpi.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "experiments/cli.hpp"
#include "solver/mpi_communicator.hpp"

namespace {

// Below this file-size limit (ulimit -f) Open MPI's start-up files may not
// fit (MPI_Init then dies with PMIx errors that name no limit), so the limit
// is named first.
constexpr rlim_t kLeastFileSizeLimit = 16 * 1024 * 1024;

}  // namespace

int main(int argc, char** argv) {
  // A write past RLIMIT_FSIZE then fails with EFBIG, which the output code
  // reports with the file's name, instead of SIGXFSZ killing the process
  // without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit fsize{};
  if (::getrlimit(RLIMIT_FSIZE, &fsize) == 0 && fsize.rlim_cur != RLIM_INFINITY && fsize.rlim_cur < kLeastFileSizeLimit)
    std::fprintf(stderr,
                 "mapmaker: warning: the file size limit (ulimit -f) is %llu KiB: if MPI fails to start below (PMIx "
                 "errors), or an output cannot be written, raise it to at least %llu KiB\n",
                 static_cast<unsigned long long>(fsize.rlim_cur / 1024),
                 static_cast<unsigned long long>(kLeastFileSizeLimit / 1024));
  MPI_Init(&argc, &argv);
  int rc = 0;
  {
    const mm::MpiCommunicator comm(MPI_COMM_WORLD);
    rc = mm::exp::cli_main(std::vector<std::string>(argv + 1, argv + argc), comm);
  }
  MPI_Finalize();
  return rc;
}
