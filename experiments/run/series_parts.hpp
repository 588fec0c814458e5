#pragma once
// A Monte-Carlo series shared out over process groups (mpi.groups, issue
// 32): which runs are shared, and the run's journal entry put together from
// the groups' parts. experiments/run/runner.cpp deals the work; each group
// solves its realisations through solve_run (RealisationShare).
#include <string>

#include "experiments/run/run_journal.hpp"
#include "experiments/spec/spec.hpp"

namespace mm::exp {

// How many groups share the realisations of this run: all of them, up to one
// realisation each, for a Monte-Carlo series whose solves do not depend on
// one another once its coarse space is made; 1 (the run dealt whole to one
// group) otherwise. A series that refines Z_D solve by solve
// (solver.refine_solves) stays whole.
int realisation_groups(const RunSpec& run, int groups);

// The journal name of group g's part of a run whose realisations `sharing`
// groups solved: <hash>.part<g>of<sharing>.
std::string part_hash(const std::string& hash, int g, int sharing);

// The entry of a run whose realisations `sharing` groups solved, put together
// by process 0 once every group is done: the parts read, their solves put
// back in order of realisation (solve k is the (k / sharing)-th of part
// k mod sharing; each group's maps were written under the run's own names),
// written as the run's entry, and the parts removed. A part that records a
// failure is the run's outcome. Throws std::runtime_error naming a part that
// cannot be read or holds too few solves.
RunRecord merge_parts(const std::string& dir, const RunSpec& run, const std::string& hash, const std::string& text,
                      int sharing);

}  // namespace mm::exp
