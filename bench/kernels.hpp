#pragma once
// The measured kernels and their floors. Each returns rows for the benchmark
// table: what was timed, its ns per sample, and the floor measured beside it.
#include <string>
#include <vector>

#include "experiments/run/problem.hpp"
#include "solver/fft_plans.hpp"

namespace mm::bench {

struct Row {
  std::string kernel;   // e.g. "A*x", "N^-1 y", "fft pair"
  std::string variant;  // e.g. "IQU", "lambda_t=8192", "threads=2"
  int threads = 1;
  std::size_t samples = 0;     // samples the ns/sample figure is per
  double ns_per_sample = 0;
  std::string floor_name;      // what ns_per_sample is compared with
  double floor_ns_per_sample = 0;
  int processes = 1;           // MPI processes of the run measured
};

struct Settings {
  int repeats = 7;
  FftPlanning planning = FftPlanning::measure;
  std::string wisdom;
};

// Stream triad a = b + s·c over n doubles; returns GB/s.
double triad_gbs(std::size_t n, int threads, int repeats);

// One r2c + c2r pair of length L, seconds (median).
double fft_pair_seconds(std::size_t L, FftPlanCache& plans, int repeats);

// De-pointing and pointing of a problem's samples, with a bandwidth floor.
std::vector<Row> pointing_rows(const Pointing& p, double triad_gbs_1, const Settings& s);

// N⁻¹ y on one interval of n samples for each λ_T, beside its FFTs alone.
std::vector<Row> inverse_noise_rows(std::size_t n, const std::vector<std::size_t>& lambdas, double sample_rate_hz,
                                    const Settings& s);

// A·x on one thread for each FFT length in lengths (0 = the automatic choice),
// to check the block-length model.
std::vector<Row> block_length_rows(const exp::Problem& pb, const std::vector<std::size_t>& lengths,
                                   const std::vector<std::vector<double>>& rows, const Settings& s);

// The two-level (A-DEF1) application for dense coarse spaces of each dimension
// in dims, beside the M_BD application and one A·x. The Z columns are smooth
// random pixel vectors; A Z is built once per dimension (dim A-products).
std::vector<Row> two_level_rows(const exp::Problem& pb, const std::vector<std::size_t>& dims, const Settings& s);

// The a posteriori set-up beyond its prior solve, for each dimension in dims:
// the Ritz vectors Z_D = V Y from m = krylov Lanczos vectors of an M_BD PCG
// solve, then A Z, E = Zᵀ A Z with its factorisation, and C = Z − M_BD A Z;
// A Z both anew (dim Z A-products) and from the basis' kept products
// (A Z = (A V) Y, solver.az_from_krylov). Each beside dim Z A-products timed
// in the same run, what A Z anew can cost no less than.
std::vector<Row> setup_rows(const exp::Problem& pb, const std::vector<std::size_t>& dims, std::size_t krylov,
                            const Settings& s);

// A·x (with its split), M_BD and one PCG iteration of an assembled problem.
std::vector<Row> system_rows(const exp::Problem& pb, int threads, double fft_floor_ns, const Settings& s);

}  // namespace mm::bench
