#pragma once
// This process's share of a simulated observation made straight into what
// the solver keeps: the scan is generated block by block (make_scan.hpp), and
// each block's samples go into the pointing P (PointingBuilder: 5 B a sample)
// before the next block is made; then the signal P x goes into the TOD, from
// the sky at P's pixels, and each interval's noise is added. The share's int64 pixels and angles
// (16 B a sample) are never held whole, so the problem's assembly holds the
// TOD and P, 13 B a sample, where the whole observation beside P took 29.
// The pointing and the TOD are bit for bit those of simulate_observation's
// observation (run_data.hpp), which `export` writes.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "experiments/run/make_scan.hpp"
#include "experiments/run/memory_phases.hpp"
#include "experiments/run/sky_at_pixels.hpp"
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
  // The input sky at those pixels, before any is excluded: (P's n_pixels ×
  // n_stokes), in the order of pointing->sky_pixels() as made; `sky_pixels`
  // keeps that order, since excluding pixels renumbers P. With these the full
  // maps are no longer needed (the map error wants the solved pixels only).
  std::vector<int64_t> sky_pixels;
  std::vector<double> sky_at_pixels;
};

// sky_at_pixels at the given pixels (each one of share.sky_pixels): the
// input map x of the solved pixels, (pixels × n_stokes).
std::vector<double> input_at(const SimulatedShare& share, std::span<const int64_t> pixels);

// run.noise's model with the knee frequency f_knee, at the scan's rate: the
// one place a run's sim::NoiseParams are made.
sim::NoiseParams noise_params(const RunSpec& run, double fknee_hz);

// The noise model of interval `interval` of the whole scan: its detector's
// own values (scan.detectors) where given, run.noise's otherwise, f_knee
// from run.noise's list by the interval's index in the pattern its detector
// traces (interval_fknee), so every detector cycles the list alike.
sim::NoiseParams interval_noise(const RunSpec& run, std::size_t interval);

// The noise model of each interval of a share (interval_noise).
std::vector<sim::NoiseParams> noise_models(const RunSpec& run, std::size_t first_interval, std::size_t intervals);

// sky: at the scan's nside, held as `holders` says (sky_at_pixels.hpp:
// with first_process the call is collective, and the other processes' sky
// is not read). comm: this process makes only its share.
// phases: where given, the phases "scan" (P and the signal) and "noise" are
// ended on it as they end. sky_used: where given, called once `sky` is no
// longer read (its values at P's pixels are in the result).
SimulatedShare simulate_share(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm,
                              MemoryPhases* phases = nullptr, const std::function<void()>& sky_used = {},
                              SkyHolders holders = SkyHolders::every_process);

}  // namespace mm::exp
