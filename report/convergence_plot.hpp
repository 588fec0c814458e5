#pragma once
// The paper's convergence figures: panels of relative residual against
// iteration, one line per run, read from a study's history.tsv. Colours follow
// the paper: red M_BD, green a priori, blue a posteriori; dash patterns tell
// the sizes (K, rank, f_knee, λ_T) apart.
#include <string>
#include <vector>

namespace mm::report {

struct Line {
  int run = 0;        // run id in history.tsv
  std::string title;  // legend
  std::string colour; // gnuplot colour name or '#rrggbb'
  int dash = 1;       // gnuplot dash type
};

struct Panel {
  std::string title;
  std::vector<Line> lines;
};

// Colour of a preconditioner / coarse space as runs.tsv names them.
std::string preconditioner_colour(const std::string& preconditioner, const std::string& coarse_space);

// Writes study_dir/png_name (and its .gp script) with the panels side by side
// in `columns` columns; returns the PNG's path, or "" if gnuplot is missing
// or fails (with a warning on stderr).
std::string draw_convergence_panels(const std::string& study_dir, const std::string& png_name,
                                    const std::vector<Panel>& panels, int columns);

}  // namespace mm::report
