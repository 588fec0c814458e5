#include "experiments/run/series_parts.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

#include "experiments/io/output_files.hpp"
#include "experiments/run/runner.hpp"
#include "experiments/run/solve_run.hpp"

namespace mm::exp {

int realisation_groups(const RunSpec& run, int groups) {
  const SolverSpec& sv = run.solver;
  if (groups <= 1 || run.noise.realisations <= 1) return 1;
  if (sv.refine_solves > 0) return 1;  // parse_spec allows it with two_level a_posteriori_cg only
  return std::min(groups, run.noise.realisations);
}

std::string part_hash(const std::string& hash, int g, int sharing) {
  return hash + ".part" + std::to_string(g) + "of" + std::to_string(sharing);
}

RunRecord merge_parts(const std::string& dir, const RunSpec& run, const std::string& hash, const std::string& text,
                      int sharing) {
  std::vector<RunRecord> parts;
  for (int g = 0; g < sharing; ++g) {
    std::string why;
    std::optional<RunRecord> part = read_journal_entry(dir, part_hash(hash, g, sharing), text, run_columns().size(),
                                                       column_of("sample_rate_hz"), why);
    if (!part)
      throw std::runtime_error("run " + std::to_string(run.index) + ": the part group " + std::to_string(g) +
                               " wrote cannot be read (" + why + ")");
    parts.push_back(std::move(*part));
  }
  RunRecord rec;
  const auto failed = std::find_if(parts.begin(), parts.end(), [](const RunRecord& p) { return records_failure(p); });
  if (failed != parts.end()) {
    rec = std::move(*failed);
  } else {
    const auto n = static_cast<std::size_t>(run.noise.realisations), groups = static_cast<std::size_t>(sharing);
    for (std::size_t k = 0; k < n; ++k) {
      RunRecord& part = parts[k % groups];
      if (k / groups >= part.solves.size())
        throw std::runtime_error("run " + std::to_string(run.index) + ": group " + std::to_string(k % groups) +
                                 "'s part holds " + std::to_string(part.solves.size()) + " solves, not realisation " +
                                 std::to_string(k));
      rec.solves.push_back(std::move(part.solves[k / groups]));
    }
  }
  rec.spec_hash = hash;
  rec.spec_text = text;
  write_journal_entry(dir, rec);
  for (int g = 0; g < sharing; ++g) remove_output(journal_entry_path(dir, part_hash(hash, g, sharing)));
  return rec;
}

}  // namespace mm::exp
