#pragma once
// An experiment's `sweep` section read into axes, checked before any run is
// formed: every key path sweepable, every value list non-empty, sweep.zip's
// lists of one length, no key swept twice, and the run count (the product of
// the axes' lengths) at most kMaxSweepRuns (docs/experiments.md, "Sweeps").
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <vector>

namespace mm::exp {

// The most runs one experiment file may expand to (a sweep's product).
constexpr std::size_t kMaxSweepRuns = 100'000;

// One axis per swept key, crossed with the others; a zip group is one axis
// whose points set several keys together.
struct SweepAxis {
  std::vector<std::string> keys;
  std::vector<std::vector<YAML::Node>> points;  // (points) × (keys) values
};

struct SweepAxes {
  std::vector<SweepAxis> axes;
  std::vector<std::string> keys;  // every swept key path, in the file's order
  std::size_t runs = 1;           // the product of the axes' lengths
};

// sweep: the section's node. input: the experiment reads an export, so only
// solver keys may be swept. Throws SpecError naming sweep.KEY or sweep.zip.KEY.
SweepAxes parse_sweep_axes(const YAML::Node& sweep, const std::string& file, bool input);

}  // namespace mm::exp
