#pragma once
// What the paper-size sections (paper_size_fig3.cpp, paper_size_sections.cpp,
// paper_regime_sections.cpp) share: one study's runs and histories, the rows
// of their convergence tables, and the sentences on Ritz values, memory, the
// regime and the commits that made the runs.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "report/convergence_plot.hpp"
#include "report/runs.hpp"

namespace mm::report {

extern const char* const kHowToRunPaperSize;

// One study of the profile: its runs and their histories.
struct Study {
  std::string dir;
  std::vector<Run> runs;
  std::map<int, std::vector<double>> histories;
  const std::vector<double>& history(const Run& r) const;
};
// dir/runs.tsv and dir/history.tsv, or nothing when either is missing.
std::optional<Study> read_study(const std::string& dir);

// How a run ended: "converged at 812", or "stopped at 2500, residual 6.8e-06".
std::string ending(const Run& r, const std::vector<double>& h);

// The Ritz values below ε_tol as the table keeps them: how many, the smallest
// ones with their residuals, and how many of those are converged.
std::string ritz_text(const Run& r);

// Peak resident memory against check's estimate, as a sentence.
std::string memory_text(const std::vector<Run>& runs);

// One row of a convergence table under kLevelHeader: the run, its ending,
// when it crossed each level, its longest plateau, its time per iteration
// and coarse set-up.
std::vector<std::string> level_row(const std::string& first, const Run& r, const std::vector<double>& h);
extern const std::vector<std::string> kLevelHeader;

// The runs of one study grouped by polariser (or all together), then by
// Run::route(): the first run of each.
std::map<std::string, std::map<std::string, Run>> by_key_and_route(const std::vector<Run>& runs, bool by_polariser);

// A convergence panel of the runs with this polariser ("" for all).
Panel panel_of(const std::string& title, const std::vector<Run>& runs, const std::string& polariser);

// The regime the runs were made in, from their runs.tsv columns: "3°/s
// (1041.7 Hz), the first K of 2048 consecutive circles"-like text built from
// the speeds, rates and layouts found; "" for tables written before them.
std::string regime_text(const std::vector<Run>& runs);

// "commit 1a2b3c4" or "commits 1a2b3c4, 5d6e7f8" of the builds that made the
// runs; "commit not recorded" for tables written before the column.
std::string commits_text(const std::vector<Run>& runs);

}  // namespace mm::report
