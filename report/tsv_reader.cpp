#include "report/tsv_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mm::report {
namespace {
std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t tab = line.find('\t', start);
    cells.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return cells;
    start = tab + 1;
  }
}
}  // namespace

Table Table::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (has its study been run?)");
  Table t;
  t.path_ = path;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty table");
  t.header_ = split_tabs(line);
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    auto cells = split_tabs(line);
    if (cells.size() != t.header_.size())
      throw std::runtime_error(path + ": line " + std::to_string(n) + " has " + std::to_string(cells.size()) +
                               " cells for " + std::to_string(t.header_.size()) + " columns");
    t.rows_.push_back(std::move(cells));
  }
  return t;
}

bool Table::has(const std::string& column) const {
  for (const auto& h : header_)
    if (h == column) return true;
  return false;
}

std::size_t Table::index(const std::string& column) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == column) return i;
  throw std::runtime_error(path_ + ": no column '" + column + "'");
}

const std::string& Table::text(std::size_t row, const std::string& column) const {
  if (row >= rows_.size()) throw std::runtime_error(path_ + ": no row " + std::to_string(row + 1));
  return rows_[row][index(column)];
}

double Table::number(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  if (s.empty() || s == "-") return std::nan("");
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(path_ + ": row " + std::to_string(row + 1) + ", column " + column + ": not a number: " + s);
}

std::vector<std::size_t> Table::where(const std::string& column, const std::string& value) const {
  const std::size_t c = index(column);
  std::vector<std::size_t> out;
  for (std::size_t r = 0; r < rows_.size(); ++r)
    if (rows_[r][c] == value) out.push_back(r);
  return out;
}

}  // namespace mm::report
