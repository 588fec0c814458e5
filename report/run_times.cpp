#include "report/run_times.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "report/section.hpp"

namespace mm::report {

std::string run_times_markdown(const std::string& times_tsv, bool regime) {
  std::ifstream in(times_tsv);
  struct Latest {
    std::string date;
    double seconds = 0;
    std::string load;  // the 15-minute load average when it ended, "" in older files
  };
  std::map<std::string, Latest> latest;
  std::vector<std::string> order;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    std::string date, study, seconds, load;
    if (!std::getline(cells, date, '\t') || !std::getline(cells, study, '\t') || !std::getline(cells, seconds, '\t'))
      continue;
    std::getline(cells, load);
    if ((study.rfind("regime_", 0) == 0) != regime) continue;
    try {
      if (!latest.count(study)) order.push_back(study);
      latest[study] = {date, std::stod(seconds), load};
    } catch (const std::exception&) {  // a line cut short by a kill
    }
  }
  if (latest.empty()) return "";
  std::vector<std::vector<std::string>> rows;
  double scaled = 0, paper = 0, paper_50hz = 0, total = 0;
  bool loads = false;
  for (const auto& study : order) {
    const Latest& l = latest[study];
    // The earlier paper-size profile (experiments/paper_size_50hz/) is totalled apart.
    const bool hz50 = study.size() >= 5 && study.compare(study.size() - 5, 5, "_50hz") == 0;
    const bool sized = !hz50 && study.find("_paper_size") != std::string::npos;
    (hz50 ? paper_50hz : sized ? paper : scaled) += l.seconds;
    total += l.seconds;
    loads = loads || !l.load.empty();
    rows.push_back({study, regime ? "regime map" : hz50 ? "paper size, 50 Hz" : sized ? "paper size" : "scaled",
                    fixed(l.seconds, 0),
                    l.date.substr(0, 16), l.load.empty() ? "–" : l.load});
  }
  std::vector<std::string> header = {"study", "profile", "seconds", "run at", "load (15 min)"};
  if (!loads) {  // tables written before the load column
    header.pop_back();
    for (auto& row : rows) row.pop_back();
  }
  const std::string intro = "Run times on this machine (the latest run of each study, `results/reproduce/times.tsv`";
  const std::string load_note = loads ? "; the load is the 15-minute load average when the study ended" : "";
  if (regime) return intro + load_note + "): " + fixed(total / 60, 1) + " min in all.\n\n" + md_table(header, rows) + "\n";
  return intro + load_note + "): scaled profile " + fixed(scaled / 60, 1) + " min, paper-size profile " +
         fixed(paper / 60, 1) + " min" +
         (paper_50hz > 0 ? ", 50 Hz paper-size profile " + fixed(paper_50hz / 60, 1) + " min" : std::string()) +
         ".\n\n" + md_table(header, rows) + "\n";
}

}  // namespace mm::report
