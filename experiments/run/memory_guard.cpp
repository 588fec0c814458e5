#include "experiments/run/memory_guard.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "experiments/run/memory_estimate.hpp"

namespace mm::exp {

std::optional<MemoryLimit> available_memory() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string key, unit;
    double kib = 0;
    if (ls >> key >> kib >> unit && key == "MemAvailable:" && unit == "kB")
      return MemoryLimit{kib * 1024, "MemAvailable in /proc/meminfo"};
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0)
    return MemoryLimit{static_cast<double>(pages) * static_cast<double>(page), "physical memory"};
  return std::nullopt;
}

std::optional<MemoryLimit> memory_limit(double override_gib) {
  if (override_gib > 0) return MemoryLimit{override_gib * 1024 * 1024 * 1024, "--memory-limit"};
  return available_memory();
}

void check_memory(const ExperimentSpec& spec, const MemoryLimit& limit) {
  for (const RunSpec& r : spec.runs) {
    double need = estimate_memory(r, spec.output).peak_bytes;
    // An import's bound from its manifest alone can be far above its need:
    // before refusing it, its pixels and weight pairs are counted.
    if (need > limit.bytes && r.input.enabled()) {
      const ImportCounts counts = count_import(r.input);
      need = estimate_memory(r, spec.output, 1, &counts).peak_bytes;
    }
    if (need > limit.bytes)
      throw ResourceError("run " + std::to_string(r.index) + " (" + r.label + ") needs about " + human_bytes(need) +
                          ", more than the " + human_bytes(limit.bytes) + " available (" + limit.source +
                          "); shrink it, or pass --force to run anyway or --memory-limit GiB to set the limit");
  }
}

}  // namespace mm::exp
