#pragma once
// Renders the sections into docs/reproduction.md.
#include <string>
#include <vector>

#include "report/section.hpp"

namespace mm::report {

struct ReportContext {
  std::string command;      // the command that made the report
  std::string commit;       // the build's commit
  std::string machine;      // cores, memory
  std::string figures_rel;  // the figures folder, relative to the markdown file
  std::string run_times = {};  // markdown: how long each study took (run_times.hpp), "" if unknown
};

std::string render_report(const std::vector<Section>& sections, const ReportContext& ctx);

}  // namespace mm::report
