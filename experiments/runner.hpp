#pragma once
// Runs every point of an experiment's sweep: simulate → assemble → solve, and
// writes under the output folder
//   runs.tsv     one row per solver run
//   history.tsv  run, iter, rel_residual
//   spec.yaml    the description as run (overrides applied)
//   convergence.png (+ convergence.gp) when plots are on
//   run<k>_map.fits with output.maps, and with plots its I maps as PNGs
// Tables are rewritten atomically after each run as *.partial and renamed over
// the final names (spec.yaml written beside them) only when the whole sweep has
// finished, so an interrupted experiment never damages the tables and spec of
// an earlier complete one. (Plots are redrawn after the tables.)
#include <string>
#include <vector>

#include "experiments/spec.hpp"
#include "solver/communicator.hpp"
#include "solver/pcg.hpp"

namespace mm::exp {

struct RunnerOptions {
  std::string out_dir;    // results/<name> when empty
  bool progress = false;  // show run k of n, iteration and residual on stderr (a terminal)
  // The processes sharing the runs (design.md section 6); null: this one alone.
  // Every process computes; process 0 writes the tables and plots.
  const Communicator* comm = nullptr;
};

struct ExperimentOutputs {
  std::string dir, runs_tsv, history_tsv, spec_yaml, convergence_png;  // png empty when not drawn
  std::vector<std::string> map_pngs;  // output.maps with plots: run<k>_{input,map,residual}_i.png, in order
};

ExperimentOutputs run_experiment(const ExperimentSpec& spec, const RunnerOptions& options);

// The columns of runs.tsv, in order.
const std::vector<std::string>& run_columns();

}  // namespace mm::exp
