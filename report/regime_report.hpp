#pragma once
// docs/regime.md: the regime map of the two-level preconditioners, from the
// studies of experiments/regime/ (run by scripts/reproduce.sh --regime).
#include <string>

#include "report/markdown.hpp"

namespace mm::report {

// The reproduction report's context (command, commit, machine, figures
// folder relative to the markdown, run times), and where the plots are copied.
struct RegimeReportContext : ReportContext {
  std::string figures_dir;
};

// results: the folder holding results/regime_<scan>/.
std::string render_regime_report(const std::string& results, const RegimeReportContext& ctx);

}  // namespace mm::report
