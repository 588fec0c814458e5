#pragma once
// Tab-separated tables, written atomically: the rows go to a temporary file
// beside the target, which is then renamed over it, so a reader (or a crash)
// never sees half a table.
#include <string>
#include <vector>

#include "experiments/io/output_files.hpp"  // write_file_atomically

namespace mm::exp {

class TsvTable {
 public:
  explicit TsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t size() const { return rows_.size(); }

  // A row: one cell per column, in order (throws on a count mismatch). Tabs
  // and line breaks inside a cell (a label from a quoted YAML value) become
  // spaces, so every row stays one line of the right number of cells.
  void add(std::vector<std::string> cells);
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  std::string str() const;
  void write(const std::string& path) const { write_file_atomically(path, str()); }

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// Formatting helpers with enough digits to round-trip.
std::string fmt_double(double v);
std::string fmt_seconds(double v);

}  // namespace mm::exp
