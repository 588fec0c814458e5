#pragma once
// Draws plots with gnuplot, without a shell: the script is written beside the
// plot (so users can edit and rerun it) and gnuplot is started with it as its
// only argument; titles and paths live inside the script as quoted strings,
// never on a command line.
#include <string>
#include <utility>
#include <vector>

namespace mm::plots {

// Quotes s as a gnuplot single-quoted string ('' stands for a quote).
std::string quote(const std::string& s);

// Whether the gnuplot executable found at configure time runs.
bool gnuplot_available();

// Writes script to script_path and runs gnuplot on it in the script's folder;
// throws std::runtime_error with gnuplot's exit status and error output on failure.
void run_gnuplot(const std::string& script_path, const std::string& script);

// Script for a convergence plot: relative residual (log scale) vs iteration,
// one line per run, read from a history TSV with columns run, iter, rel_residual.
// runs: (run id, legend title). Paths are relative to the script's folder.
std::string convergence_script(const std::string& png_name, const std::string& title, const std::string& history_tsv,
                               const std::vector<std::pair<int, std::string>>& runs);

// Script for the paper's figure 1: for each run (one row of points, bottom to
// top) its extreme eigenvalues on a log axis, read from a TSV with columns run,
// which, index, value. runs: (run id, legend title).
std::string spectrum_script(const std::string& png_name, const std::string& title, const std::string& spectrum_tsv,
                            const std::vector<std::pair<int, std::string>>& runs);

}  // namespace mm::plots
