#pragma once
// Peak resident memory of whole mapmaker runs, as users run them: the
// mapmaker binary beside this one, as child processes (mpirun for two
// processes), each run's peak read from its runs.tsv (peak_rss_mib, the
// largest process). Each row stands beside the target of issue 17 as its
// floor, so that ratio_to_floor ≤ 1 means the target is met:
//   imported case 1:  16 B a sample + the pixel domain + 32 MiB;
//   simulated case 1: 24 B a sample + the input sky maps + 32 MiB;
//   2 processes:      each process ≤ 0.6 × the 1-process peak,
// and the slope (B a sample) and fixed part (MiB) of a multi-interval
// import fitted over its sizes. Every run takes one thread, so that one and
// two processes compare alike.
#include <string>
#include <vector>

#include "bench/kernels.hpp"

namespace mm::bench {

struct MemoryBenchSettings {
  std::string mapmaker;  // the mapmaker binary
  std::string mpiexec;   // mpirun (empty: no 2-process rows)
  std::string work_dir;  // exports, results and logs of the child runs
  bool quick = false;    // small problems: a smoke test of the rows, not of the targets
};

std::vector<Row> memory_rows(const MemoryBenchSettings& settings);

}  // namespace mm::bench
