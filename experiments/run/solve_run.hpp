#pragma once
// One run of a sweep (experiments/run/runner.hpp): its problem simulated or
// read, its preconditioner set up, each of its realisations solved, its maps
// written, and the rows and histories it adds to the tables.
#include <cstddef>
#include <optional>
#include <string>

#include "experiments/io/import_counts.hpp"
#include "experiments/run/memory_phases.hpp"
#include "experiments/run/run_journal.hpp"
#include "experiments/run/runner.hpp"
#include "experiments/run/sky_cache.hpp"
#include "experiments/spec/spec.hpp"
#include "solver/communicator.hpp"

namespace mm::exp {

// What every run of a sweep shares: the experiment, the runner's options,
// the processes that solve it (a group's, under mpi.groups), the output
// folder and the skies synthesised so far.
struct RunContext {
  const ExperimentSpec& spec;
  const RunnerOptions& options;
  const Communicator& comm;
  const std::string& dir;
  SkyCache& skies;
  bool draw_maps;  // output.maps with plots, and gnuplot found
};

// The label of solve k of a run: the run's, with the realisation in a Monte-Carlo series.
std::string solve_label(const RunSpec& run, std::size_t k);

// File prefix of solve k's map PNGs in the journal folder.
std::string map_png_tag(const std::string& hash, std::size_t k);

// The detail column: why a run fell back or stopped short, "-" when neither.
// One TSV cell: tabs and line breaks become spaces.
std::string detail_text(const std::string& fallback, const std::string& stop_detail);

// Position of a column in run_columns().
std::size_t column_of(const char* name);

// Whether a run's record is a recorded failure: one row whose reason is
// "error" (the runner's failure_record).
bool records_failure(const RunRecord& rec);

// Which realisations of a run's Monte-Carlo series this group solves and
// records (mpi.groups): k ≡ group (mod groups). A series whose Z_D comes from
// its first solve (a_posteriori_cg) has realisation 0 solved by every group,
// each for its own Z_D, and recorded by group 0 only.
struct RealisationShare {
  int group = 0, groups = 1;
  bool records(int k) const { return k % groups == group; }
};

// Simulates and solves one run, or this group's share of its realisations;
// returns what it adds to the outputs, its solves in order of realisation
// (maps already written, beside its journal entry, by each group's process
// 0). imported: for an import, what its arrays turned out to hold (for the
// memory estimate), set once its problem is assembled.
RunRecord solve_run(const RunSpec& run, const RunContext& cx, const std::string& hash, MemoryPhases& phases,
                    std::optional<ImportCounts>& imported_counts, const RealisationShare& share = {});

}  // namespace mm::exp
