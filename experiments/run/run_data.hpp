#pragma once
// Everything one run solves: the simulated observation turned into the
// operators of the problem, and every right-hand side it needs (one per noise
// realisation, plus the "previous system" of an a posteriori coarse space).
// The scan is streamed into the Problem's compressed pointing as it is
// simulated (simulated_share.hpp), and the TOD freed before returning.
#include <cstdint>
#include <functional>
#include <vector>

#include "experiments/run/memory_phases.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/sky_at_pixels.hpp"
#include "experiments/spec/spec.hpp"
#include "sim/cmb_sky.hpp"
#include "solver/communicator.hpp"

namespace mm::exp {

struct RunData {
  Problem pb;
  std::vector<std::vector<double>> bs;  // (realisations) b = Pᵀ N⁻¹ d of each realisation solved, else empty
  std::vector<std::vector<double>> binned_bs;  // (realisations) Pᵀ diag(N⁻¹) d, for the binned maps
  std::vector<double> prior_b;          // b of a noise-only realisation, when asked for
  std::size_t samples = 0, intervals = 0;  // of the whole scan, over all processes
  double sim_s = 0;        // scan, sky (unless cached) and TOD
  double operators_s = 0;  // pointing, N⁻¹, M_BD and every b
  // A simulated run's input map x at this process's solved pixels (n_pixels
  // × n_stokes), for the map error; empty for an import (it reads its own).
  std::vector<double> truth;
};

// sky: the run's sky at the scan's nside (unused with run.input), held as
// `holders` says (sky_at_pixels.hpp). with_prior: also build prior_b. comm:
// this process simulates (or reads, with run.input) and holds only its share
// of the intervals.
// phases: where given, the phases "scan" and "noise" (or "read") and
// "operators" are ended on it as they end. sky_used: where given, called once
// `sky` is no longer read (after the scan, before the noise), so that the
// caller may free it then. solved: (realisations) which realisations get a
// right-hand side, the first always (empty: all); the others' bs and
// binned_bs are left empty and their noise is never drawn (a share of a
// Monte-Carlo series under mpi.groups).
RunData prepare_run(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm, bool with_prior,
                    MemoryPhases* phases = nullptr, const std::function<void()>& sky_used = {},
                    SkyHolders holders = SkyHolders::every_process, const std::vector<bool>& solved = {});

// This process's share of the run's observation, realisation
// run.noise.realisation: what `run` solves and `export` writes.
sim::Observation simulate_observation(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm);

}  // namespace mm::exp
