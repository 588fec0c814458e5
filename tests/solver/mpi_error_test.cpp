// A failing MPI call is a named error (MpiError), not Open MPI's abort: the
// communicator sets MPI_ERRORS_RETURN, and check_mpi gives MPI's own text.
#include <gtest/gtest.h>

#include <string>

#include "solver/mpi_communicator.hpp"

namespace mm {
namespace {

TEST(MpiErrors, AFailedCallThroughTheCommunicatorsHandlerIsANamedError) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(nullptr, nullptr);  // ctest runs each test in its own process
  const MpiCommunicator comm(MPI_COMM_WORLD);
  EXPECT_EQ(comm.size(), 1);
  // Without MPI_ERRORS_RETURN this call would abort the test process.
  double x = 1;
  try {
    check_mpi(MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DATATYPE_NULL, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
    ADD_FAILURE() << "an invalid datatype passed";
  } catch (const MpiError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("MPI_Allreduce: ", 0), 0u) << what;
    // Open MPI names the first argument it rejects ("MPI_ERR_OP: invalid reduce operation").
    EXPECT_NE(what.find("MPI_ERR_"), std::string::npos) << what;
    EXPECT_NE(what.find("invalid"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(check_mpi(MPI_SUCCESS, "MPI_Barrier"));
  MPI_Finalize();
}

}  // namespace
}  // namespace mm
