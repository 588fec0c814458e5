#include "experiments/run/memory_phases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <malloc.h>

#include "experiments/run/peak_memory.hpp"

namespace mm::exp {

MemoryPhases::MemoryPhases() : known_(reset_peak_rss()), file_at_start_(file_rss_bytes()) {}

void MemoryPhases::end_phase(std::string name) {
  if (!known_) return;
  const double peak = peak_rss_bytes();
  peaks_.emplace_back(std::move(name), peak);
  private_peak_ = std::max(private_peak_, peak - file_at_start_);
  // What the phase freed goes back to the system: glibc keeps freed heap
  // memory (and, once a large block has been freed, serves blocks up to
  // 32 MiB from the heap), so without this the process would keep the
  // largest phase's footprint for the rest of the run, and the next
  // phase's peak could not be told from it.
  malloc_trim(0);
  reset_peak_rss();
  file_at_start_ = file_rss_bytes();
}

double MemoryPhases::peak() const {
  double p = 0;
  for (const auto& [name, bytes] : peaks_) p = std::max(p, bytes);
  return p;
}

std::string MemoryPhases::summary(const Communicator& comm) const {
  std::vector<int64_t> mine;
  for (const auto& [name, bytes] : peaks_) mine.push_back(static_cast<int64_t>(bytes));
  // Every process ended the same phases: gathered, process r's phase k is at r·n + k.
  const std::vector<int64_t> all = comm.allgather(mine);
  const std::size_t n = mine.size();
  std::string out;
  for (std::size_t k = 0; k < n; ++k) {
    int64_t largest = 0;
    for (std::size_t at = k; at < all.size(); at += n) largest = std::max(largest, all[at]);
    out += (k ? ";" : "") + peaks_[k].first + "=" +
           std::to_string(static_cast<int64_t>(std::llround(static_cast<double>(largest) / (1024.0 * 1024.0))));
  }
  return out.empty() ? "-" : out;
}

}  // namespace mm::exp
