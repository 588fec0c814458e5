#include "python/collective_errors.hpp"

#include <exception>
#include <string>
#include <vector>

#include "experiments/validate_problem.hpp"

namespace mm::py_api {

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
      throw exp::DataError("process " + std::to_string(r) + " of " + std::to_string(comm.size()) +
                           " failed its checks (its own exception says why): nothing was solved");
}

}  // namespace mm::py_api
