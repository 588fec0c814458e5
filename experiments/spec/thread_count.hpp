#pragma once
// How many OpenMP threads each process runs when solver.threads is auto: all
// the cores this process may use, shared out among the processes on its machine,
// so that neither a lone run leaves cores idle nor an mpirun oversubscribes them.
#include "experiments/spec/spec.hpp"
#include "solver/communicator.hpp"

namespace mm::exp {

// The threads for auto, in this order: OMP_NUM_THREADS when set to a positive
// integer; else the machine's cores divided by the processes on it, but no more
// than the cores in this process's affinity mask (mpirun binds each process to
// its share, a cgroup or taskset may restrict it), and at least 1. The inputs are
// parameters so that the rule can be tested; threads_for_this_process reads them.
int auto_threads(int usable_cores, int machine_cores, int ranks_on_node, const char* omp_num_threads);
int threads_for_this_process(const Communicator& comm);

// Sets every run's solver.threads that is auto (0) to threads_for_this_process.
void resolve_auto_threads(ExperimentSpec& spec, const Communicator& comm);

}  // namespace mm::exp
