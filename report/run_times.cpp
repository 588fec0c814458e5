#include "report/run_times.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "report/section.hpp"

namespace mm::report {

std::string run_times_markdown(const std::string& times_tsv, bool regime) {
  std::ifstream in(times_tsv);
  std::map<std::string, std::pair<std::string, double>> latest;  // study → (date, seconds)
  std::vector<std::string> order;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    std::string date, study, seconds;
    if (!std::getline(cells, date, '\t') || !std::getline(cells, study, '\t') || !std::getline(cells, seconds)) continue;
    if ((study.rfind("regime_", 0) == 0) != regime) continue;
    try {
      if (!latest.count(study)) order.push_back(study);
      latest[study] = {date, std::stod(seconds)};
    } catch (const std::exception&) {  // a line cut short by a kill
    }
  }
  if (latest.empty()) return "";
  std::vector<std::vector<std::string>> rows;
  double scaled = 0, paper = 0;
  for (const auto& study : order) {
    const auto& [date, s] = latest[study];
    const bool sized = study.find("_paper_size") != std::string::npos;
    (sized ? paper : scaled) += s;
    rows.push_back({study, sized ? "paper size" : "scaled", fixed(s, 0), date.substr(0, 16)});
  }
  if (regime) {
    double total = 0;
    for (const auto& study : order) total += latest[study].second;
    for (auto& row : rows) row[1] = "regime map";
    return "Run times on this machine (the latest run of each study, `results/reproduce/times.tsv`): " +
           fixed(total / 60, 1) + " min in all.\n\n" + md_table({"study", "profile", "seconds", "run at"}, rows) + "\n";
  }
  return "Run times on this machine (the latest run of each study, `results/reproduce/times.tsv`): scaled profile " +
         fixed(scaled / 60, 1) + " min, paper-size profile " + fixed(paper / 60, 1) + " min.\n\n" +
         md_table({"study", "profile", "seconds", "run at"}, rows) + "\n";
}

}  // namespace mm::report
