#pragma once
// Peak resident memory phase by phase within one run (sky, scan, noise,
// operators, coarse space, solves): which phase sets the run's peak, and by
// how much, is what a memory change has to be aimed at (issue 17). Each
// phase's peak is the kernel's high-water mark from the phase's start
// (peak_memory.hpp), so a phase's figure includes what earlier phases left
// resident.
#include <string>
#include <utility>
#include <vector>

#include "solver/communicator.hpp"

namespace mm::exp {

class MemoryPhases {
 public:
  // Starts the first phase (resets the high-water mark).
  MemoryPhases();
  // Ends the current phase under `name` and starts the next. A phase that
  // never ran (a cached sky, no coarse space) is simply not ended.
  void end_phase(std::string name);
  // Whether the kernel let the high-water mark be reset: without it the
  // phases cannot be told apart and nothing is recorded.
  bool known() const { return known_; }
  // (name, peak bytes) of each phase ended on this process, in order.
  const std::vector<std::pair<std::string, double>>& peaks() const { return peaks_; }
  // The largest phase's peak: the run's peak on this process (0 if unknown).
  double peak() const;
  // The largest phase's peak less the file-backed pages resident when the
  // phase began (binary, shared libraries: file_rss_bytes): what this process
  // holds that other processes on its node do not share, an upper bound
  // since those pages only grow within a phase (0 if unknown).
  double private_peak() const { return private_peak_; }

  // "sky=124;scan=59;noise=106;…": each phase's peak in MiB, the largest over the
  // processes (collective: every process must have ended the same phases).
  std::string summary(const Communicator& comm) const;

 private:
  bool known_ = false;
  std::vector<std::pair<std::string, double>> peaks_;
  double file_at_start_ = 0;  // file_rss_bytes() when the current phase began
  double private_peak_ = 0;  // never below 0: the largest of 0 and every phase's
};

}  // namespace mm::exp
