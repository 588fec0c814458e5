#pragma once
// The regime map's plots (docs/regime.md): families of curves of a two-level
// preconditioner's gain over M_BD against one physical variable, a panel per
// polariser (rows) and coarse space (columns), a colour per f_knee, solid
// for the points at the study's common speed (the rate series) and dashed
// for those at its common rate (the speed series).
#include <string>

#include "report/regime_points.hpp"

namespace mm::report {

// x_variable: one of kRegimeVariables; time: the time gain (set-up included)
// instead of the iteration gain. Writes study.dir/png_name, its .gp script
// and the .tsv it plots; returns the PNG's path, or "" when gnuplot is
// missing or fails (with a warning).
std::string draw_regime_curves(const RegimeStudy& study, const std::string& x_variable, bool time,
                               const std::string& png_name);

}  // namespace mm::report
