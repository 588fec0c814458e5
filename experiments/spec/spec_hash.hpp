#pragma once
// The identity of a run for `mapmaker run --resume`: a canonical text of
// everything in its resolved spec that affects its rows and files, and a
// 64-bit FNV-1a hash of that text (16 hex digits, the spec_hash column).
//
// In: every RunSpec field (scan, noise, sky, solver, seed; defaults filled in,
// numbers with 17 digits, so `0.5` and `0.50` agree), output.spectrum_steps
// and output.maps. Out: the run's index and label (its place in the sweep and
// the sweep's wording), output.plots, the process count (results do not
// depend on it) and the binary's version.
#include <string>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// One "key=value" line per field. A field added to the spec structs must be
// added here, or runs differing only in it would be taken for one another.
std::string canonical_run_text(const RunSpec& run, const OutputSpec& output);

std::string spec_hash(const RunSpec& run, const OutputSpec& output);

}  // namespace mm::exp
