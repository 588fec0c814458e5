#pragma once
// The `inputs` mode: the paper's figure 2, the inputs of the simulations.
// For each run: its hit map (HEALPix FITS and a PNG), the first row of its N⁻¹
// (the diagonal left out, as in the paper); for the first run, its CMB sky
// (FITS with I, Q, U and a PNG of I). Nothing is solved.
#include <string>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// Writes the files under dir; returns the names written (relative to dir).
std::vector<std::string> write_inputs_figure(const ExperimentSpec& spec, const std::string& dir);

}  // namespace mm::exp
