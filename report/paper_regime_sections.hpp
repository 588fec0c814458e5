#pragma once
// The sections of docs/reproduction.md that frame the verdicts rather than
// reproduce a figure: the scan-speed study that fixes the paper-size profile's
// regime (experiments/paper_size/scan_speed.yaml), how this suite's method and
// profiles differ from the paper's, and which preconditioner to use, with
// the measured time gains and break-even counts.
#include <string>

#include "report/section.hpp"

namespace mm::report {

// M_BD's (and the a priori preconditioner's) iterations and the map error
// against the scan speed at the paper's circle length, with a plot.
Section scan_speed_section(const std::string& results);

// The choices that differ from the paper's, each with where it is said.
Section method_differences_section();

// For each paper-size problem run here: the time of one solve with its
// set-up against M_BD's, and after how many solves on the same A (a
// Monte-Carlo series) each two-level set-up has paid for itself.
Section which_preconditioner_section(const std::string& results);

}  // namespace mm::report
