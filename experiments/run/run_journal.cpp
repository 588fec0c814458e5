#include "experiments/run/run_journal.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/io/file_digest.hpp"
#include "experiments/io/tsv_table.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    cells.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return cells;
    start = tab + 1;
  }
}

}  // namespace

std::string journal_entry_path(const std::string& out_dir, const std::string& hash) {
  return (fs::path(out_dir) / "journal" / (hash + ".tsv")).string();
}

std::string journal_map_path(const std::string& out_dir, const std::string& hash, std::size_t k) {
  return (fs::path(out_dir) / "journal" / (hash + ".map" + std::to_string(k) + ".fits")).string();
}

void write_journal_entry(const std::string& out_dir, const RunRecord& record) {
  std::ostringstream s;
  s << "mapmaker-journal\t2\n";
  std::istringstream text(record.spec_text);
  for (std::string line; std::getline(text, line);) s << "spec\t" << line << '\n';
  for (std::size_t k = 0; k < record.solves.size(); ++k) {
    const SolveRecord& sv = record.solves[k];
    s << "solve\t" << k;
    for (const auto& c : sv.row) s << '\t' << c;
    s << '\n';
    for (std::size_t i = 0; i < sv.history.size(); ++i) {
      s << "history\t" << k << '\t' << sv.history[i];
      if (i < sv.coarse_drift.size()) s << '\t' << sv.coarse_drift[i];
      s << '\n';
    }
    for (const auto& row : sv.spectrum) {
      s << "spectrum\t" << k;
      for (const auto& c : row) s << '\t' << c;
      s << '\n';
    }
    if (!sv.kappa.empty()) s << "kappa\t" << k << '\t' << sv.kappa << '\n';
    if (!sv.map_digest.empty()) s << "map\t" << k << '\t' << sv.map_digest << '\n';
  }
  // Version 2: the end line carries the digest of every line before it, so
  // an entry edited by hand (an iterations cell, a history line) is not taken.
  const std::string body = s.str();
  s << "end\t" << record.solves.size() << '\t' << text_digest(body) << '\n';
  fs::create_directories(fs::path(out_dir) / "journal");
  write_file_atomically(journal_entry_path(out_dir, record.spec_hash), s.str());
}

std::optional<RunRecord> read_journal_entry(const std::string& out_dir, const std::string& hash,
                                            const std::string& spec_text, std::size_t n_columns,
                                            std::size_t oldest_columns, std::string& why) {
  const std::string path = journal_entry_path(out_dir, hash);
  std::ifstream in(path);
  if (!in) {
    why = "no entry";
    return std::nullopt;
  }
  RunRecord rec;
  rec.spec_hash = hash;
  bool ended = false;
  int line_no = 0, version = 0;
  std::string body;  // the text before the end line, for its digest
  auto bad = [&](const std::string& what) {
    why = path + " line " + std::to_string(line_no) + ": " + what;
    return std::nullopt;
  };
  // The solve a line names must be the last one opened: lines come in order.
  auto solve_of = [&](const std::vector<std::string>& c) -> SolveRecord* {
    if (c.size() < 2 || rec.solves.empty() || c[1] != std::to_string(rec.solves.size() - 1)) return nullptr;
    return &rec.solves.back();
  };
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (ended) return bad("text after the end line");
    const auto c = split_tabs(line);
    const std::string& tag = c[0];
    if (tag != "end") body += line + '\n';
    if (line_no == 1) {
      if (line == "mapmaker-journal\t1") version = 1;  // written before entries carried a digest
      else if (line == "mapmaker-journal\t2") version = 2;
      else return bad("not a mapmaker journal (version 1 or 2)");
    } else if (tag == "spec" && c.size() == 2) {
      rec.spec_text += c[1] + "\n";
    } else if (tag == "solve") {
      if ((c.size() != n_columns + 2 && c.size() != oldest_columns + 2) || c[1] != std::to_string(rec.solves.size()))
        return bad("a solve line of " + std::to_string(c.size()) + " cells, expected " + std::to_string(n_columns + 2));
      rec.solves.push_back({{c.begin() + 2, c.end()}, {}, {}, {}, {}});
      rec.solves.back().row.resize(n_columns, "-");  // an older entry's columns not yet written
    } else if (tag == "history" && (c.size() == 3 || c.size() == 4)) {
      SolveRecord* s = solve_of(c);
      if (!s) return bad("history of an unknown solve");
      if ((c.size() == 4) != (s->coarse_drift.size() == s->history.size()) && !s->history.empty())
        return bad("history lines with and without a coarse drift");
      s->history.push_back(c[2]);
      if (c.size() == 4) s->coarse_drift.push_back(c[3]);
    } else if (tag == "spectrum" && c.size() == 5) {
      SolveRecord* s = solve_of(c);
      if (!s) return bad("spectrum of an unknown solve");
      s->spectrum.push_back({c[2], c[3], c[4]});
    } else if (tag == "kappa" && c.size() == 3) {
      SolveRecord* s = solve_of(c);
      if (!s) return bad("kappa of an unknown solve");
      s->kappa = c[2];
    } else if (tag == "map" && c.size() == 3) {
      SolveRecord* s = solve_of(c);
      if (!s) return bad("map of an unknown solve");
      s->map_digest = c[2];
    } else if (tag == "end" && c.size() == (version == 1 ? 2u : 3u)) {
      if (c[1] != std::to_string(rec.solves.size())) return bad("end line counts " + c[1] + " solves");
      if (version == 2 && c[2] != text_digest(body)) return bad("the entry's digest does not match its text (edited?)");
      ended = true;
    } else {
      return bad("unexpected line");
    }
  }
  if (!ended) {
    why = path + ": incomplete (no end line)";
    return std::nullopt;
  }
  if (rec.spec_text != spec_text) {
    why = path + ": written for another spec with the same hash";
    return std::nullopt;
  }
  return rec;
}

}  // namespace mm::exp
