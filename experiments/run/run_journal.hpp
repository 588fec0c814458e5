#pragma once
// The journal of `mapmaker run`: one file per completed run under
// OUT/journal/, so that `run --resume` can skip the runs an interrupted sweep
// already finished. Each entry is written atomically (temporary file + rename)
// as soon as its run completes, and holds everything the run adds to the
// tables, numbered within the run (solve 0 … n−1): the final tables renumber
// the solves by their place in the current sweep and take the label from it.
//
// File format (tab-separated, one record per line, the first cell its tag):
//   mapmaker-journal 1
//   spec <line of canonical_run_text>            (every line of it)
//   solve <k> <cells of runs.tsv, run_columns() order>
//   history <k> <rel_residual> [<coarse_drift>]  (iterations 0, 1, … in order)
//   spectrum <k> <which> <index> <value>
//   kappa <k> <κ as printed in the spectrum legend>
//   map <k> <file_digest() of journal_map_path(k)>   (with output.maps)
//   end <number of solves>
// An entry without its end line, or whose spec text differs from the run's,
// is not used; nor is one whose map is missing or no longer matches its digest.
#include <optional>
#include <string>
#include <vector>

namespace mm::exp {

struct SolveRecord {
  std::vector<std::string> row;  // (run_columns()) its runs.tsv cells; run and label are replaced when tabled
  std::vector<std::string> history;  // (iterations + 1) rel_residual of iteration 0, 1, …
  std::vector<std::vector<std::string>> spectrum;  // rows (which, index, value) of spectrum.tsv
  std::string kappa;  // κ for the spectrum plot's legend; empty without a spectrum
  std::string map_digest = {};  // file_digest() of its journal map; empty without output.maps
  std::vector<std::string> coarse_drift = {};  // like history, ‖Qᵀrᵢ‖/‖rᵢ‖ (deflation_guard.hpp), or empty
};

struct RunRecord {
  std::string spec_hash;  // spec_hash() of the run
  std::string spec_text;  // canonical_run_text() of the run
  std::vector<SolveRecord> solves;
};

// OUT/journal/<hash>.tsv, and the solved map of solve k beside it.
std::string journal_entry_path(const std::string& out_dir, const std::string& hash);
std::string journal_map_path(const std::string& out_dir, const std::string& hash, std::size_t k);

void write_journal_entry(const std::string& out_dir, const RunRecord& record);

// The entry of the run with this hash and spec text, or nothing (why says
// why: missing, incomplete, another spec, a bad line). Its solve lines hold
// n_columns cells, or oldest_columns (an entry written before the columns
// since were appended; they are read as "-").
std::optional<RunRecord> read_journal_entry(const std::string& out_dir, const std::string& hash,
                                            const std::string& spec_text, std::size_t n_columns,
                                            std::size_t oldest_columns, std::string& why);

}  // namespace mm::exp
