#pragma once
// How long each profile took: results/reproduce/times.tsv, appended by
// scripts/reproduce.sh (date, study, seconds and, since the regime map, the
// 15-minute load average; the last line of a study is its latest run), as a markdown paragraph with the scaled and the paper-size
// totals, or with the regime map's (its studies are named regime_*).
#include <string>

namespace mm::report {

// regime: only the regime map's studies, else all the others. "" when the
// file is missing or holds none of them.
std::string run_times_markdown(const std::string& times_tsv, bool regime = false);

}  // namespace mm::report
