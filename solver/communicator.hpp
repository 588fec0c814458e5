#pragma once
// The one place where processes talk to each other. Algorithms take a
// Communicator by reference; SerialCommunicator serves tests and single-process
// runs, the MPI implementation (docs/method.md, "Parallel layout") slots in behind the same
// interface.
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

namespace mm {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Processes on this machine (this one included): they share its cores.
  virtual int ranks_on_this_node() const = 0;
  // In-place element-wise sum over all processes.
  virtual void allreduce_sum(std::span<double> values) const = 0;
  // Every process's values, concatenated in rank order (same on all processes).
  virtual std::vector<int64_t> allgather(std::span<const int64_t> local) const = 0;
  // Process root's values, copied into every process's (of the same length on all).
  virtual void broadcast(std::span<double> values, int root) const = 0;
  virtual void broadcast(std::span<int64_t> values, int root) const = 0;
  // Ends every process after an error that only some of them met (the others
  // would wait in a reduction for ever). Returns only in serial.
  virtual void abort(int code) const = 0;
  // The processes of the same `color` as a communicator of their own, ranked
  // as in this one (collective). A single process is its own group.
  virtual std::unique_ptr<Communicator> split(int color) const;
};

class SerialCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int ranks_on_this_node() const override { return 1; }
  void allreduce_sum(std::span<double>) const override {}
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override {
    return std::vector<int64_t>(local.begin(), local.end());
  }
  void broadcast(std::span<double>, int) const override {}
  void broadcast(std::span<int64_t>, int) const override {}
  void abort(int) const override {}
};

inline std::unique_ptr<Communicator> Communicator::split(int) const {
  if (size() == 1) return std::make_unique<SerialCommunicator>();
  throw std::logic_error("Communicator::split: not supported by this communicator");
}

}  // namespace mm
