#pragma once
// pointing_kernels.hpp's run kernels on AVX-512, for CPUs that have it (F, BW
// and VL). This file is built with -ffp-contract=off: each output is the same
// unfused products and sums, in the same order, as the plain loops.
//
// De-pointing: a run of up to 16 samples is one step with no data-dependent
// branch: its value for each weight pair formed once in a register, each
// sample's picked from it by the sample's pair index, all 16 written by two
// stores (masked only in the window's last 16 samples). Pointing:
// each run's I, Q, U sums advance together in one register, a sample a step.
#include <cstddef>

#include "solver/pointing_kernels.hpp"

namespace mm::avx512 {

// Largest weight table the kernels take: one register of 8 doubles each for
// cos 2ψ and sin 2ψ (every simulated polariser schedule has 4 pairs).
inline constexpr std::size_t kMaxPairs = 8;

bool available();

// As mm::depoint_runs and mm::point_add_runs, for p.pairs ≤ kMaxPairs and begin < end.
void depoint_runs(const TabledRuns& p, const double* map, std::size_t begin, std::size_t end, double* out);
void point_add_runs(const TabledRuns& p, const double* tod, std::size_t begin, std::size_t end, double* map);

}  // namespace mm::avx512
