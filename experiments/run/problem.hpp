#pragma once
// The join of sim and solver: turns a time domain (simulated, or imported from
// an export directory) into the operators of the map-making problem (pointing,
// N⁻¹, pixel domain, M_BD, A, b). Both sources pass the same checks
// (validate_problem.hpp) on the way.
#include <memory>
#include <span>
#include <vector>

#include "experiments/run/validate_problem.hpp"
#include "experiments/spec/spec.hpp"
#include "sim/observation.hpp"
#include "solver/block_diagonal.hpp"
#include "solver/communicator.hpp"
#include "solver/fft_plans.hpp"
#include "solver/inverse_noise.hpp"
#include "solver/pixel_domain.hpp"
#include "solver/pointing.hpp"
#include "solver/system_matrix.hpp"

namespace mm::exp {

struct Problem {
  std::unique_ptr<FftPlanCache> plans;
  // Held by pointer: the operators keep references, and a Problem is moved.
  std::unique_ptr<Pointing> pointing;
  std::unique_ptr<InverseNoise> noise;
  std::unique_ptr<PixelDomain> domain;
  std::unique_ptr<BlockDiagonal> bd;
  std::unique_ptr<SystemMatrix> a;
  std::vector<double> b;          // (n_pixels × n_stokes) Pᵀ N⁻¹ d
  std::vector<double> binned_b;   // (n_pixels × n_stokes) Pᵀ diag(N⁻¹) d, for the binned map (map_products.hpp)
  std::size_t observed_pixels = 0;  // before exclusion, over all processes
  std::size_t excluded_pixels = 0;  // never solved for: rcond below the threshold
  std::size_t flagged_samples = 0;  // pixel −1 in the data (kFlaggedPixel), over all processes
  // Per solved pixel of this process, over all processes: samples that see
  // it, and its I, Q, U block's reciprocal condition number (the map products).
  std::vector<double> hits, rcond;
  std::size_t first_interval = 0;   // this process's share of the intervals starts here …
  std::size_t total_intervals = 0;  // … of this many in the whole scan
};

// This process's share of a problem's time domain, whatever its source.
struct TimeDomain {
  SampleOrigin origin;                       // where the share sits in the whole, for error messages
  int nside = 0;                             // of the pixel indices, RING
  int n_stokes = 3;                          // 3: I, Q, U; 1: I
  std::span<const int64_t> pixels;           // (n_samples) HEALPix index of each sample
  std::vector<double> qu_weights;            // (n_samples × 2) cos 2ψ, sin 2ψ; empty for I (moved into P)
  // (n_samples) polariser angle, instead of qu_weights (simulated data): P is
  // built from it (Pointing::build), so a schedule's few pairs are tabled and
  // the dense weights never held.
  std::span<const double> psi_rad;
  // P built already, block by block as the data were read and checked (an
  // import: pointing_builder.hpp), instead of pixels and weights, so that
  // neither is ever held whole.
  std::unique_ptr<Pointing> pointing;
  std::span<const double> tod;               // (n_samples) d, read for b only
  std::vector<std::size_t> interval_begin;   // (n_intervals + 1) local offsets, from 0
  std::vector<std::vector<double>> ninv_rows;  // (n_intervals) N⁻¹ first rows
  std::size_t lambda_t = 0;                  // configured λ_T, for the messages
};

// Builds everything after validating td. The spans must outlive the call only.
Problem assemble_problem(TimeDomain td, const SolverSpec& spec, const Communicator& comm);

// A simulated observation as a time domain (the N⁻¹ rows from its noise
// models); obs must outlive the result. first_sample: index in the whole scan
// of obs's first sample (its share under MPI).
TimeDomain simulated_time_domain(const sim::Observation& obs, const SolverSpec& spec, std::size_t first_sample);

// First rows of N⁻¹ for each interval of obs, exactly as the solver uses them
// (band min(λ_T, n − 1), apodized if asked): (n_intervals) × (λ + 1).
std::vector<std::vector<double>> inverse_noise_rows(const sim::Observation& obs, const SolverSpec& spec);
// The same for intervals at interval_begin (n_intervals + 1 offsets) with the given noise models;
// first_interval: the first one's index in the whole scan, for messages. A row the solver
// cannot use (c_0 not > 0, a lag not finite) is a DataError naming the noise keys.
std::vector<std::vector<double>> inverse_noise_rows(std::span<const std::size_t> interval_begin,
                                                    const std::vector<sim::NoiseParams>& noise, const SolverSpec& spec,
                                                    std::size_t first_interval = 0);

}  // namespace mm::exp
