#pragma once
// The Communicator over an MPI communicator (Open MPI). The only file of the
// solver that includes mpi.h; the caller owns MPI_Init / MPI_Finalize.
#include <mpi.h>

#include "solver/communicator.hpp"

namespace mm {

class MpiCommunicator final : public Communicator {
 public:
  explicit MpiCommunicator(MPI_Comm comm = MPI_COMM_WORLD);
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int ranks_on_this_node() const override { return node_size_; }
  void allreduce_sum(std::span<double> values) const override;
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override;
  void abort(int code) const override { MPI_Abort(comm_, code); }

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1, node_size_ = 1;
};

}  // namespace mm
