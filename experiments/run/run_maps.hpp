#pragma once
// A solve's map as `run` writes it: the FITS file (with its products under
// output.products) into the run's journal, written a chunk of pixels at a
// time by every process together, and, with output.plots, its three PNGs of
// I beside it (experiments/run/solve_run.hpp calls it once per solve).
#include <span>
#include <string>
#include <vector>

#include "experiments/run/problem.hpp"
#include "experiments/run/solve_run.hpp"
#include "experiments/spec/spec.hpp"

namespace mm::exp {

// Solve x's map, with its products under output.products, into the journal
// as `path`, and its plots beside it (tag) where drawn; returns the file's
// digest on the writer, "" elsewhere. Collective: every process contributes
// its pixels, a chunk at a time (fits_maps.hpp), so no full-sky copy is made
// but the I map the plots need. binned_b: Pᵀ diag(N⁻¹) d, for the products;
// input_i: (12 nside²) the input sky's I, for the plots; label: their titles'.
std::string write_run_map(const RunContext& cx, const RunSpec& run, const Problem& pb, std::span<const double> x,
                          std::span<const double> binned_b, const std::string& path, const std::string& tag,
                          const std::vector<double>& input_i, const std::string& label);

}  // namespace mm::exp
