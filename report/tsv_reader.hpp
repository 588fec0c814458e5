#pragma once
// Reads the suite's tab-separated tables (runs.tsv, history.tsv, …) back:
// a header line of column names, then one row per line. Errors name the file
// and the column or row.
#include <string>
#include <vector>

namespace mm::report {

class Table {
 public:
  static Table read(const std::string& path);  // throws std::runtime_error if missing or ragged

  const std::string& path() const { return path_; }
  std::size_t size() const { return rows_.size(); }
  bool has(const std::string& column) const;
  const std::string& text(std::size_t row, const std::string& column) const;
  double number(std::size_t row, const std::string& column) const;  // "-" and "" read as NaN

  // Rows whose column equals value, in order.
  std::vector<std::size_t> where(const std::string& column, const std::string& value) const;

 private:
  std::size_t index(const std::string& column) const;
  std::string path_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace mm::report
