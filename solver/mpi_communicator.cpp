#include "solver/mpi_communicator.hpp"

#include <stdexcept>
#include <string>

namespace mm {

void check_mpi(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(rc, text, &length) != MPI_SUCCESS) length = 0;
  int error_class = 0;
  MPI_Error_class(rc, &error_class);
  throw MpiError(std::string(call) + ": " + std::string(text, static_cast<std::size_t>(length)) + " (error class " +
                 std::to_string(error_class) + ")");
}

MpiCommunicator::MpiCommunicator(MPI_Comm comm) : comm_(comm) {
  check_mpi(MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
  check_mpi(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check_mpi(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
  // Collective, like the constructor's callers: every process builds its
  // communicator at the same point.
  MPI_Comm node = MPI_COMM_NULL;
  check_mpi(MPI_Comm_split_type(comm_, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node), "MPI_Comm_split_type");
  check_mpi(MPI_Comm_size(node, &node_size_), "MPI_Comm_size");
  check_mpi(MPI_Comm_free(&node), "MPI_Comm_free");
}

MpiCommunicator::~MpiCommunicator() {
  if (owned_) MPI_Comm_free(&comm_);
}

std::unique_ptr<Communicator> MpiCommunicator::split(int color) const {
  MPI_Comm part = MPI_COMM_NULL;
  check_mpi(MPI_Comm_split(comm_, color, rank_, &part), "MPI_Comm_split");
  auto c = std::make_unique<MpiCommunicator>(part);
  c->owned_ = true;
  return c;
}

void MpiCommunicator::allreduce_sum(std::span<double> values) const {
  if (size_ == 1) return;
  if (values.size() > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("allreduce_sum: vector too long");
  check_mpi(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, comm_),
            "MPI_Allreduce");
}

std::vector<int64_t> MpiCommunicator::allgather(std::span<const int64_t> local) const {
  if (size_ == 1) return std::vector<int64_t>(local.begin(), local.end());
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  check_mpi(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "MPI_Allgather");
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    displs[static_cast<std::size_t>(r)] = total;
    total += counts[static_cast<std::size_t>(r)];
  }
  std::vector<int64_t> all(static_cast<std::size_t>(total));
  check_mpi(MPI_Allgatherv(local.data(), n, MPI_INT64_T, all.data(), counts.data(), displs.data(), MPI_INT64_T, comm_),
            "MPI_Allgatherv");
  return all;
}

namespace {
template <class T>
void broadcast_values(std::span<T> values, int root, MPI_Datatype type, MPI_Comm comm) {
  if (values.size() > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("broadcast: vector too long");
  check_mpi(MPI_Bcast(values.data(), static_cast<int>(values.size()), type, root, comm), "MPI_Bcast");
}
}  // namespace

void MpiCommunicator::broadcast(std::span<double> values, int root) const {
  if (size_ > 1) broadcast_values(values, root, MPI_DOUBLE, comm_);
}

void MpiCommunicator::broadcast(std::span<int64_t> values, int root) const {
  if (size_ > 1) broadcast_values(values, root, MPI_INT64_T, comm_);
}

}  // namespace mm
