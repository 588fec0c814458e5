#pragma once
// The join of sim and solver: turns a simulated Observation into the operators
// of the map-making problem (pointing, N⁻¹, pixel domain, M_BD, A, b).
#include <memory>
#include <vector>

#include "experiments/spec.hpp"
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
  std::size_t observed_pixels = 0;  // before exclusion, over all processes
  std::size_t excluded_pixels = 0;  // never solved for: rcond below the threshold
  std::size_t first_interval = 0;   // this process's share of the intervals starts here …
  std::size_t total_intervals = 0;  // … of this many in the whole scan
};

// Builds everything; obs.tod is read for b only. The observation's pointing
// arrays can be dropped afterwards (the Problem holds its own compressed copy).
Problem assemble_problem(const sim::Observation& obs, const SolverSpec& spec, const Communicator& comm);

}  // namespace mm::exp
