#pragma once
// A map-making problem given as numpy arrays, in the export's layout
// (docs/data_format.md), turned into this process's TimeDomain
// (experiments/run/problem.hpp). Under MPI each process passes its own
// intervals: their samples, pointing, TOD and noise rows.
#include <pybind11/pybind11.h>

#include <memory>

#include "experiments/run/problem.hpp"
#include "experiments/spec/spec.hpp"
#include "python/array_views.hpp"
#include "solver/communicator.hpp"

namespace mm::py_api {

// The arguments that describe the problem (Python objects, unchecked).
struct ArrayArguments {
  pybind11::object pixels;     // (n) HEALPix index per sample (RING, or NEST with nest), int64 (int32 read too)
  pybind11::object intervals;  // (K × 2) [begin, end), tiling this process's n samples in order
  pybind11::object psi;        // (n) polariser angle, rad: stokes IQU; or None
  pybind11::object weights;    // (n × 3) 1, cos 2ψ, sin 2ψ, or (n × 1) ones; or None (I, unless psi)
  pybind11::object ninv_rows;  // (K × (λ + 1)) first rows of N⁻¹; or None …
  pybind11::object noise;      // … or a dict of PSD parameters per interval: sigma2_k2, fknee_hz
                               //   (scalars or (K)), sample_rate_hz (scalar)
  pybind11::object flags;      // (n) bool or integer, nonzero where a sample is flagged; or None
  int nside = 0;
  bool nest = false;           // pixels in NEST ordering: made RING before anything reads them
};

// What the rows are built from: this decides the lambda_t the options must have.
// Returns the λ of ninv_rows (columns − 1), or −1 when the noise is given as a PSD.
long rows_lambda(const ArrayArguments& args);

// This process's share: td views pixels and psi (keep the share alive,
// unmoved, while td is used); td.tod is left empty for the caller.
struct ArrayShare {
  IndexArray pixels;
  RealArray psi;  // the polariser angles when given: P tables their weights (TimeDomain::psi_rad)
  exp::TimeDomain td;
  std::size_t total_samples = 0, total_intervals = 0;  // over all processes
};

// Checks the dtypes, shapes, the intervals' tiling and the I weights (the
// values themselves are checked by assemble_problem, validate_problem.hpp),
// and builds the N⁻¹ rows: from ninv_rows as the import reads them, or from
// the PSD parameters as a simulation does (spec.lambda_t, spec.apodize).
// Collective: every process throws when one fails.
std::unique_ptr<ArrayShare> array_share(const ArrayArguments& args, const exp::SolverSpec& spec,
                                        const Communicator& comm);

// The source named by the data checks' messages ("arrays: tod is nan at …").
inline constexpr const char* kArraySource = "arrays";

}  // namespace mm::py_api
