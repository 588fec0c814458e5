#pragma once
// Runs every point of an experiment's sweep: simulate → assemble → solve, and
// writes under the output folder
//   runs.tsv     one row per solver run
//   history.tsv  run, iter, rel_residual
//   spec.yaml    the description as run (overrides applied)
//   convergence.png (+ convergence.gp) when plots are on
//   run<k>_map.fits with output.maps, and with plots its I maps as PNGs
//   journal/     one entry per completed run (run_journal.hpp), for --resume
// After each run its journal entry is written and the tables so far are
// rewritten as *.partial. Only when the whole sweep has finished is the result
// (spec.yaml, the tables, maps, plots) written, into a staging folder beside
// the output folder, and swapped in with one rename (output_staging.hpp), so
// an interrupted or failed experiment leaves the previous complete result
// byte for byte and a reader never sees parts of two. With resume, a run
// whose spec_hash has a complete entry is taken from it instead of being
// solved. Process 0 holds the folder's lock (folder_lock.hpp) throughout.
// An output that cannot be written (OutputError) stops the sweep.
// A run that fails is recorded as its outcome, journal entry included, and
// the sweep goes on: on one process, any error while simulating or solving
// it; with several, the failures they agree on (CollectiveFailure: bad data
// in any process's share, all_or_none.hpp), recorded with the same message
// as alone. Any other error raised under several processes still stops every
// process, since one raised by some cannot be told apart from one raised by
// all. Resume takes a recorded failure from the journal too unless
// retry_failed.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/run/progress.hpp"
#include "experiments/spec/spec.hpp"
#include "solver/communicator.hpp"
#include "solver/pcg.hpp"

namespace mm::exp {

struct RunnerOptions {
  std::string out_dir;    // results/<name> when empty
  // Progress of each solve on stderr: redrawn in place on a terminal, a line
  // every 30 s in a log (progress.hpp), or none.
  ProgressMode progress = ProgressMode::off;
  // The processes sharing the runs (docs/method.md, "Parallel layout"); null: this one alone.
  // Every process computes; process 0 writes the tables and plots.
  const Communicator* comm = nullptr;
  bool resume = false;  // skip the runs with a complete journal entry
  bool retry_failed = false;  // with resume: solve again the runs whose entry records a failure
  // Other result folders whose journal entries stand for identical runs
  // (same spec_hash and spec text): a run found there with a success is
  // copied into this folder's journal instead of solved (e.g. the weak
  // scaling study's N-process run that is the strong study's). Searched in
  // order, after this folder's own journal when resuming.
  std::vector<std::string> reuse_dirs;
  // Called between runs and after every iteration when set; throws
  // Interrupted to stop the sweep there (the Python module's Ctrl-C, which
  // Python's own handler only flags). The journal keeps the runs finished.
  std::function<void()> check_interrupt;
};

// Thrown by check_interrupt: not a run's failure, so it ends the sweep.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ExperimentOutputs {
  std::string dir, runs_tsv, history_tsv, spec_yaml, convergence_png;  // png empty when not drawn
  std::vector<std::string> map_fits;  // output.maps: run<k>_map.fits, in order
  std::vector<std::string> map_pngs;  // output.maps with plots: run<k>_{input,map,residual}_i.png, in order
  // Process 0 only: "run K (LABEL): REASON" of every solve that did not
  // converge, resumed ones included (the CLI's --strict fails on any).
  std::vector<std::string> not_converged;
  // Process 0 only: "run K (LABEL): MESSAGE" of every run that failed (an
  // exception while simulating or solving it, recorded as its outcome: its
  // row says reason "error", the message in detail), resumed ones included.
  std::vector<std::string> failed;
  int resumed_runs = 0;  // runs taken from the journal
};

ExperimentOutputs run_experiment(const ExperimentSpec& spec, const RunnerOptions& options);

// The columns of a run's row, in order: runs.tsv's first columns (scripts
// read them by position, 1 … 48; never insert one in the middle, append).
const std::vector<std::string>& run_columns();
// The columns of runs.tsv: run_columns() then spec_hash (spec_hash.hpp).
const std::vector<std::string>& run_table_columns();

}  // namespace mm::exp
