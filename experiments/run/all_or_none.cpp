#include "experiments/run/all_or_none.hpp"

#include <exception>
#include <string>
#include <vector>

namespace mm::exp {

void all_or_none(const Communicator& comm, const std::function<void()>& step) {
  std::exception_ptr failure;
  try {
    step();
  } catch (...) {
    failure = std::current_exception();
  }
  if (comm.size() == 1) {
    if (failure) std::rethrow_exception(failure);
    return;
  }
  std::vector<double> failed(static_cast<std::size_t>(comm.size()), 0.0);
  failed[static_cast<std::size_t>(comm.rank())] = failure ? 1.0 : 0.0;
  comm.allreduce_sum(failed);
  if (failure) std::rethrow_exception(failure);
  for (std::size_t r = 0; r < failed.size(); ++r)
    if (failed[r] > 0)
      throw DataError("process " + std::to_string(r) + " of " + std::to_string(comm.size()) +
                      " failed its checks (its own exception says why): nothing was solved");
}

void all_fail_alike(const Communicator& comm, const std::function<void()>& step) {
  std::exception_ptr failure;
  std::string message;
  try {
    step();
  } catch (const std::exception& e) {
    failure = std::current_exception();
    message = e.what();
  } catch (...) {
    failure = std::current_exception();
    message = "unknown error";
  }
  if (comm.size() == 1) {
    if (failure) std::rethrow_exception(failure);
    return;
  }
  // Each process contributes its message's length (−1: no failure), then the
  // message, one character per element; the gather is in rank order, so the
  // first message met is the lowest failing rank's.
  std::vector<int64_t> mine{failure ? static_cast<int64_t>(message.size()) : -1};
  for (const unsigned char c : message) mine.push_back(c);
  const std::vector<int64_t> all = comm.allgather(mine);
  std::size_t at = 0;
  while (at < all.size() && all[at] < 0) ++at;
  if (at == all.size()) return;
  std::string first;
  for (int64_t i = 1; i <= all[at]; ++i) first.push_back(static_cast<char>(all[at + static_cast<std::size_t>(i)]));
  throw CollectiveFailure(first);
}

}  // namespace mm::exp
