#pragma once
// What solve(), Solver.solve() and solve_export() return: the full-sky map
// (healpy's layout, UNSEEN outside the solved pixels), the hits, and the
// solve's record (iterations, residual history, stop reason, timings, dim Z
// and the Ritz values), as one read-only Python object, mapmaker.Result.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "python/solve_session.hpp"

namespace mm::py_api {

// healpy.UNSEEN: the value HEALPix gives a pixel without data.
inline constexpr double kUnseen = -1.6375e30;

struct Result {
  pybind11::array map;   // (3, 12 nside²) I, Q, U or (12 nside²) I, K_CMB; UNSEEN where not solved
  pybind11::array hits;  // (12 nside²) int64 samples per pixel (excluded pixels included)
  // The map products (experiments/run/map_products.hpp), UNSEEN outside the solved pixels:
  pybind11::array rcond;   // (12 nside²) reciprocal condition number of each pixel's I, Q, U block
  pybind11::array cov;     // (6, 12 nside²) II IQ IU QQ QU UU of (Pᵀ diag(N⁻¹) P)⁻¹, K²; (12 nside²) for I
  pybind11::array binned;  // as map: the binned (white-noise weighted) map, K_CMB
  int nside = 0;
  std::string stokes;  // IQU | I
  int iterations = 0;
  bool converged = false;
  std::string reason;         // converged | max_iterations | breakdown | stagnation (runs.tsv's names)
  std::string detail;         // why it stopped short, or why a converged solve is odd; "" otherwise
  pybind11::array residuals;  // (iterations + 1) ‖rᵢ‖/‖b‖, the history.tsv column
  double true_residual = 0;   // ‖b − A x‖/‖b‖ recomputed at the end
  pybind11::array coarse_drift;  // (iterations + 1) ‖Qᵀrᵢ‖/‖rᵢ‖ of A-DEF2 from the deflated start, else empty
  int restorations = 0;          // of Zᵀ r = 0 by the deflation guard (one A-product each)
  std::string preconditioner, coarse_space, variant, fallback;
  std::size_t dim_z = 0;
  pybind11::array ritz_values, ritz_residuals;  // (dim Z) a posteriori: the kept Ritz pairs
  std::size_t solved_pixels = 0, observed_pixels = 0, excluded_pixels = 0;
  std::size_t samples = 0, intervals = 0;  // over all processes
  pybind11::dict timings;                  // seconds (…_s) and milliseconds per A-product part (…_ms)
};

// hits: (12 nside²) over all processes. binned_b: exp::binned_rhs of the
// solve's TOD. assemble_s: the operators' set-up. Collective (the maps are
// summed over the processes); call with the GIL held.
Result make_result(const SolveOutcome& outcome, const exp::Problem& pb, int nside, const std::vector<int64_t>& hits,
                   std::span<const double> binned_b, std::size_t samples, std::size_t intervals, double assemble_s);

// Samples per pixel over all processes, (12 nside²). pixels: this process's, checked in range. Collective.
std::vector<int64_t> hit_counts(std::span<const int64_t> pixels, int nside, const Communicator& comm);
// The same from this process's counts already made (12 nside², e.g. an
// import's, counted as it read the pixels). Collective.
std::vector<int64_t> summed_hits(std::vector<double> local, const Communicator& comm);

void bind_result(pybind11::module_& m);

}  // namespace mm::py_api
