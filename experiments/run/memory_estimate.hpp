#pragma once
// What a run will allocate, from its spec alone (nothing is simulated): used by
// `mapmaker check` to say how much memory a configuration needs, and by `run`
// and `check` to refuse a run that would not fit (memory_guard.hpp).
// Where a size is only known while solving (dim Z, the iterations whose
// Lanczos vectors a_posteriori_cg keeps) its bound from the spec is counted.
#include <cstddef>
#include <string>

#include "experiments/io/import_counts.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/spec/spec.hpp"
#include "sim/scan.hpp"

namespace mm::exp {

struct MemoryEstimate {
  sim::ScanSize size;
  double simulation_bytes = 0;  // P and the TOD as the scan streams in, and the longest interval's noise generation
  double solver_bytes = 0;      // compressed pointing + N⁻¹'s FFTs (buffers, plans, spectra) + pixel-domain vectors
  double rhs_bytes = 0;         // the right-hand sides beyond the first (Monte-Carlo series, prior solve), and
                                // every realisation's binned Pᵀ diag(N⁻¹) d
  double krylov_bytes = 0;      // Arnoldi/Lanczos bases (a posteriori set-up, spectrum study), at their bound
  double coarse_bytes = 0;      // two-level: Z (when dense) and A Z, at most dim Z columns each
  double sky_bytes = 0;         // a_lm and maps at the sky's nside
  double map_sky_bytes = 0;     // the I, Q, U maps at the scan's nside, held until the problem is assembled
  double process_bytes = 0;     // the process itself (binary, libraries, MPI), in every phase
  double peak_bytes = 0;        // the largest of the phases, which do not all coexist
};

// output: its spectrum_steps adds an Arnoldi basis. processes: the run's MPI
// processes; the estimate is then each process's (`check` and the memory
// guard estimate the whole run on one process, an upper bound for a machine).
// counts: an import's pixels and weight pairs, counted from its arrays
// (import_counts.hpp); without them its pixels are bounded by
// min(samples, 12 nside²) and its weights counted dense.
MemoryEstimate estimate_memory(const RunSpec& run, const OutputSpec& output = {}, int processes = 1,
                               const ImportCounts* counts = nullptr);
std::string human_bytes(double bytes);

}  // namespace mm::exp
