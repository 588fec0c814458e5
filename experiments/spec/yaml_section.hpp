#pragma once
// Reading one YAML mapping into typed values while checking every key: each
// read is recorded, and finish() rejects whatever was not read, listing the
// keys the section accepts. Errors name file and key path.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "experiments/spec/spec_error.hpp"

namespace mm::exp {

class YamlSection {
 public:
  // node may be undefined (section absent: every key takes its default).
  YamlSection(YAML::Node node, std::string path, std::string file);

  std::string path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }
  bool has(const std::string& key) const;

  // Reads key as T (bool, int, uint64_t, double, std::string), or returns fallback if absent.
  template <class T>
  T get(const std::string& key, T fallback);
  // A number or a non-empty list of numbers, as a list.
  std::vector<double> number_list(const std::string& key, std::vector<double> fallback);
  // A nested mapping.
  YamlSection section(const std::string& key);
  // The value as a plain YAML node, read as known (undefined if absent): for
  // values whose shape the caller checks itself (a list of sizes, a free-form tree).
  YAML::Node raw(const std::string& key);

  // Range rules; each throws SpecError "<path>: must be …, got <value>".
  double positive(const std::string& key, double fallback);
  double non_negative(const std::string& key, double fallback);
  int int_at_least(const std::string& key, int fallback, int minimum);
  std::string one_of(const std::string& key, std::string fallback, const std::vector<std::string>& allowed);

  // Throws on the first key that no get/section call asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw SpecError(file_, path_of(key), message);
  }

 private:
  YAML::Node node_;
  std::string path_, file_;
  mutable std::set<std::string> known_;
};

}  // namespace mm::exp
