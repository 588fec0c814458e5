#pragma once
// The `noise_filter` mode: the paper's figure 11 (appendix on the noise
// correlation length). For each run, the band-limited (and optionally
// apodized) first row of N⁻¹ the solver would use, and the inverse power
// spectrum that row implies,
//
//   S(f) = c_0 + 2 Σ_{k=1..λ} c_k cos(2π f k t_samp),
//
// beside the exact t_samp / P(f). The band limit and the apodization flatten
// S below some frequency; the paper's appendix puts that at
// f_defl = 1/(π λ_T t_samp). noise_filter.tsv records, per run, f_defl and the
// measured f_flat: the highest frequency at which S falls below half the
// exact inverse spectrum. Nothing is simulated or solved.
#include <string>
#include <vector>

#include "experiments/spec/spec.hpp"

namespace mm::exp {

// Writes noise_filter.tsv, ninv_filter_rows.tsv, ninv_filter_psd.tsv and (with
// plots) noise_filter.png under dir; returns the names written.
std::vector<std::string> write_noise_filter_figure(const ExperimentSpec& spec, const std::string& dir);

}  // namespace mm::exp
