#pragma once
// Refuses, before anything is allocated, an experiment whose largest run is
// estimated (memory_estimate.hpp) to need more memory than the machine has.
#include <optional>
#include <stdexcept>
#include <string>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// A run that would not fit: `run` and `check` exit 1 with its message, unless --force.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MemoryLimit {
  double bytes = 0;    // the most a run may need
  std::string source;  // where the figure comes from, for the message
};

// MemAvailable of /proc/meminfo (what can be allocated without swapping),
// else the physical memory (sysconf), else nothing.
std::optional<MemoryLimit> available_memory();

// The limit: override_gib when > 0 (--memory-limit), else available_memory().
std::optional<MemoryLimit> memory_limit(double override_gib);

// Throws ResourceError naming the first run (index, label, estimate) whose
// peak estimate exceeds the limit, the limit and its source, and the ways out.
void check_memory(const ExperimentSpec& spec, const MemoryLimit& limit);

}  // namespace mm::exp
