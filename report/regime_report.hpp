#pragma once
// docs/regime.md: the regime map of the two-level preconditioners, from the
// studies of experiments/regime/ (run by scripts/reproduce.sh --regime).
#include <string>

namespace mm::report {

struct RegimeReportContext {
  std::string command;      // the command that made the report
  std::string commit;       // the build's commit
  std::string machine;      // cores, memory
  std::string figures_dir;  // where the plots are copied
  std::string figures_rel;  // the same, relative to the markdown file
  std::string run_times;    // markdown: each study's run time, "" if unknown
};

// results: the folder holding results/regime_<scan>/.
std::string render_regime_report(const std::string& results, const RegimeReportContext& ctx);

}  // namespace mm::report
