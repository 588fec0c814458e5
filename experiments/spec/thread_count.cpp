#include "experiments/spec/thread_count.hpp"

#include <sched.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

namespace mm::exp {

namespace {
// The cores this process may run on, else those of the machine.
int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// A positive integer, else 0.
int positive_integer(const char* s) {
  if (s == nullptr || *s == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  return (*end == '\0' && v > 0 && v < 1 << 16) ? static_cast<int>(v) : 0;
}
}  // namespace

int auto_threads(int usable_cores, int machine_cores, int ranks_on_node, const char* omp_num_threads) {
  if (const int omp = positive_integer(omp_num_threads); omp > 0) return omp;
  const int share = std::max(1, machine_cores / std::max(1, ranks_on_node));
  return std::max(1, std::min(usable_cores, share));
}

int threads_for_this_process(const Communicator& comm) {
  return auto_threads(usable_cores(), std::max(1, static_cast<int>(std::thread::hardware_concurrency())),
                      comm.ranks_on_this_node(), std::getenv("OMP_NUM_THREADS"));
}

void resolve_auto_threads(ExperimentSpec& spec, const Communicator& comm) {
  const int n = threads_for_this_process(comm);
  for (auto& run : spec.runs)
    if (run.solver.threads == 0) run.solver.threads = n;
}

}  // namespace mm::exp
