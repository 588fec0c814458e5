#include "solver/mpi_communicator.hpp"

#include <stdexcept>

namespace mm {

MpiCommunicator::MpiCommunicator(MPI_Comm comm) : comm_(comm) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  // Collective, like the constructor's callers: every process builds its
  // communicator at the same point.
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(comm_, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &node_size_);
  MPI_Comm_free(&node);
}

void MpiCommunicator::allreduce_sum(std::span<double> values) const {
  if (size_ == 1) return;
  if (values.size() > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("allreduce_sum: vector too long");
  MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, comm_);
}

std::vector<int64_t> MpiCommunicator::allgather(std::span<const int64_t> local) const {
  if (size_ == 1) return std::vector<int64_t>(local.begin(), local.end());
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    displs[static_cast<std::size_t>(r)] = total;
    total += counts[static_cast<std::size_t>(r)];
  }
  std::vector<int64_t> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(local.data(), n, MPI_INT64_T, all.data(), counts.data(), displs.data(), MPI_INT64_T, comm_);
  return all;
}

}  // namespace mm
