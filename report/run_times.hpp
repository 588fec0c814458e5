#pragma once
// How long each profile took: results/reproduce/times.tsv, appended by
// scripts/reproduce.sh (date, study, seconds; the last line of a study is its
// latest run), as a markdown paragraph with the scaled and the paper-size totals.
#include <string>

namespace mm::report {

// "" when the file is missing or empty.
std::string run_times_markdown(const std::string& times_tsv);

}  // namespace mm::report
