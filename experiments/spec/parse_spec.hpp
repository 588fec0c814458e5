#pragma once
// YAML experiment descriptions → ExperimentSpec. Every key is checked: an
// unknown key, a wrong type, an out-of-range value or a missing file throws a
// SpecError naming the key path, before any work starts.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// Applies one "key.path=value" override to the tree; value is read as YAML
// (so "0.5", "true", "[1, 2]" have their YAML types). Missing maps are created.
void apply_override(YAML::Node& root, const std::string& assignment, const std::string& file);

// Parses a whole description. data_root: where relative file names are looked
// up when not found from the current directory (the repository root).
ExperimentSpec parse_experiment(YAML::Node root, const std::string& file, const std::string& data_root);

// Reads the file, applies the overrides in order, parses.
ExperimentSpec load_experiment(const std::string& file, const std::vector<std::string>& overrides,
                               const std::string& data_root);

// The paper's case number of a scan type ("1" for grid).
std::string case_of(const std::string& scan_type);

}  // namespace mm::exp
