#pragma once
// This process's share of a simulated observation made straight into what
// the solver keeps: the scan is generated block by block (make_scan.hpp), and
// each block's samples go into the pointing P (PointingBuilder: 5 B a sample)
// and its signal into the TOD before the next block is made; each interval's
// noise is added once the scan is done. The share's int64 pixels and angles
// (16 B a sample) are never held whole, so the problem's assembly holds the
// TOD and P, 13 B a sample, where the whole observation beside P took 29.
// The pointing and the TOD are bit for bit those of simulate_observation's
// observation (run_data.hpp), which `export` writes.
#include <memory>
#include <vector>

#include "experiments/run/make_scan.hpp"
#include "experiments/run/memory_phases.hpp"
#include "experiments/spec/spec.hpp"
#include "sim/cmb_sky.hpp"
#include "sim/noise.hpp"
#include "solver/communicator.hpp"
#include "solver/pointing.hpp"

namespace mm::exp {

struct SimulatedShare {
  ScanShare scan;                        // where the share lies; its samples are in `pointing`
  int n_stokes = 3;
  std::vector<sim::NoiseParams> noise;   // (intervals) noise model of each
  std::vector<double> tod;               // (samples) d = P x + n, realisation run.noise.realisation
  std::unique_ptr<Pointing> pointing;    // P over the HEALPix pixels the share sees
};

// The noise model of each interval of a share: f_knee cycles through
// run.noise.fknee_list by the interval's index in the whole scan.
std::vector<sim::NoiseParams> noise_models(const RunSpec& run, std::size_t first_interval, std::size_t intervals);

// sky: at the scan's nside. comm: this process makes only its share.
// phases: where given, the phases "scan" (P and the signal) and "noise" are
// ended on it as they end.
SimulatedShare simulate_share(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm,
                              MemoryPhases* phases = nullptr);

}  // namespace mm::exp
