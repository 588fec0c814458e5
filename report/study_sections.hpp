#pragma once
// One function per study of the paper (docs/method.md, "The paper's studies"): each reads its study's
// results (results/<name>/…), draws the paper-style plot where the runner's
// own plot is not enough, and states the paper's claims beside the measured
// values. A study whose results are missing gives a section saying so.
#include <string>

#include "report/section.hpp"

namespace mm::report {

// results: the folder holding one sub-folder per study (default results/).
Section table1_section(const std::string& results);
Section fig1_section(const std::string& results);
Section fig2_section(const std::string& results);
Section fig3_section(const std::string& results);
Section fig4_section(const std::string& results);
Section fig5_section(const std::string& results);
Section fig6_section(const std::string& results);
Section fig7_section(const std::string& results);
Section fig8_9_section(const std::string& results);
Section fig10_section(const std::string& results);
Section fig11_section(const std::string& results);

}  // namespace mm::report
