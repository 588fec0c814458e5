#pragma once
// The `sizes` mode: the paper's table 1 (problem sizes per case), counted from
// the scans alone. Observed pixels are counted by streaming the pointing into a
// bitmap, so case 3 at its full size (2e9 samples) needs no TOD in memory.
#include <string>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// Writes dir/table1.tsv: run, case, scan, polariser, intervals, pixels, samples,
// paper_pixels, paper_samples, pixels_over_paper; returns its path.
std::string write_sizes_table(const ExperimentSpec& spec, const std::string& dir);

}  // namespace mm::exp
