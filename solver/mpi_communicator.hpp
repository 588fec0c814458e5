#pragma once
// The Communicator over an MPI communicator (Open MPI). The only file of the
// solver that includes mpi.h; the caller owns MPI_Init / MPI_Finalize.
#include <mpi.h>

#include <stdexcept>
#include <string>

#include "solver/communicator.hpp"

namespace mm {

// A failed MPI call, named: "MPI_Allreduce: MPI_ERR_TRUNCATE: message truncated".
struct MpiError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Throws MpiError for any rc but MPI_SUCCESS, with MPI's own text for it.
void check_mpi(int rc, const char* call);

// The constructor sets MPI_ERRORS_RETURN on comm, so that a failing call
// becomes an MpiError the CLI reports (exit 1) instead of Open MPI's abort
// without a word of ours.
class MpiCommunicator final : public Communicator {
 public:
  explicit MpiCommunicator(MPI_Comm comm = MPI_COMM_WORLD);
  ~MpiCommunicator() override;  // frees a communicator split() made
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int ranks_on_this_node() const override { return node_size_; }
  void allreduce_sum(std::span<double> values) const override;
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override;
  void broadcast(std::span<double> values, int root) const override;
  void broadcast(std::span<int64_t> values, int root) const override;
  void abort(int code) const override { MPI_Abort(comm_, code); }
  std::unique_ptr<Communicator> split(int color) const override;

 private:
  MPI_Comm comm_;
  bool owned_ = false;  // made by split(): freed with this object
  int rank_ = 0, size_ = 1, node_size_ = 1;
};

}  // namespace mm
