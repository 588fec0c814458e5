#pragma once
// The paper-size profile (experiments/paper_size/*.yaml, scripts/reproduce.sh
// --paper-size) beside the scaled studies of figures 3, 5 and 8–10: each
// function adds its tables and plots to the scaled section and, when the
// profile's results are there, fills every claim's paper_size measurement and
// takes the verdict and its reason from it. Without them the section says how
// to run the profile and keeps the scaled verdicts.
#include <string>

#include "report/section.hpp"

namespace mm::report {

// The claims are matched by their place in the scaled section: figure 3's
// (a priori, a posteriori), figure 5's (polarised, I only), figures 8–9's
// (a posteriori, a priori, with the set-up) and figure 10's (one).
void add_fig3_paper_size(Section& s, const std::string& results);
void add_fig5_paper_size(Section& s, const std::string& results);
void add_fig8_9_paper_size(Section& s, const std::string& results);
void add_fig10_paper_size(Section& s, const std::string& results);

}  // namespace mm::report
