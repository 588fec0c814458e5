#pragma once
// `mapmaker export`: each run's simulated problem written as NumPy .npy arrays
// plus manifest.yaml (docs/data_format.md), so other map-makers can run on
// exactly our data and `input: {dir: …}` can read it back bit for bit.
// One run goes to out_dir itself; a sweep of n runs to out_dir/run1 … run<n>.
#include <string>
#include <vector>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

struct ExportedProblem {
  std::string dir;       // holds manifest.yaml and the arrays
  double bytes = 0;      // size of the arrays written
  double seconds = 0;    // simulation and writing
};

// Simulates on this process alone (the caller refuses MPI). Throws SpecError
// before any work if a run cannot be exported (input.dir set, noise.realisations > 1).
std::vector<ExportedProblem> export_problems(const ExperimentSpec& spec, const std::string& out_dir);

}  // namespace mm::exp
