#include "experiments/spec/sweep_axes.hpp"

#include <algorithm>
#include <cstdio>

#include "experiments/spec/spec_error.hpp"
#include "experiments/spec/yaml_tree.hpp"

namespace mm::exp {

namespace {

class AxisReader {
 public:
  AxisReader(const std::string& file, bool input) : file_(file), input_(input) {}

  // The values of one swept key, checked; kpath names it in messages.
  std::vector<YAML::Node> values(const std::string& key, const YAML::Node& list, const std::string& kpath,
                                 bool zipped) {
    const auto parts = split_path(key);
    if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
      throw SpecError(file_, kpath, "expected a key path such as noise.fknee_hz, got '" + key + "'");
    const auto& head = parts.front();
    if (head != "scan" && head != "noise" && head != "sky" && head != "solver" && head != "seed")
      throw SpecError(file_, kpath, "only scan, noise, sky, solver keys and seed can be swept");
    if (input_ && head != "solver")
      throw SpecError(file_, kpath, "with input.dir the data come from the files: only solver keys can be swept");
    if (!list.IsSequence() || list.size() == 0)
      throw SpecError(file_, kpath, "expected a non-empty list of values, got " + scalar_text(list));
    // A key swept twice (an axis and sweep.zip) would be set by whichever
    // axis comes last: refused.
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] == key)
        throw SpecError(file_, kpath,
                        std::string("swept twice (also in ") + (zipped_[i] ? "sweep.zip" : "sweep") +
                            "): sweep each key once");
    keys_.push_back(key);
    paths_.push_back(kpath);
    zipped_.push_back(zipped);
    values_.emplace_back(list.begin(), list.end());
    return values_.back();
  }

  // A swept section's mappings are merged into the section, so a swept
  // section and a swept key inside it may be crossed (solver: [{…}, {…}]
  // with solver.lambda_t), unless a mapping sets that key too: then which
  // value a run gets would depend on the axes' order (issue 31).
  void refuse_key_set_twice() const {
    for (std::size_t a = 0; a < keys_.size(); ++a)
      for (std::size_t b = 0; b < keys_.size(); ++b) {
        if (a == b || keys_[b].rfind(keys_[a] + ".", 0) != 0) continue;
        const auto rest = split_path(keys_[b].substr(keys_[a].size() + 1));
        for (const YAML::Node& v : values_[a])
          if (sets(v, rest))
            throw SpecError(file_, paths_[b],
                            "also set by the swept section " + paths_[a] + " (its value " + scalar_text(v) +
                                "): sweep each key once");
      }
  }

  const std::vector<std::string>& keys() const { return keys_; }

 private:
  // Whether mapping v holds the key path rest. Node::reset rebinds (operator=
  // would write into the tree), and a const lookup adds no key.
  static bool sets(const YAML::Node& v, const std::vector<std::string>& rest) {
    YAML::Node n;
    n.reset(v);
    for (const auto& part : rest) {
      const YAML::Node& here = n;
      if (!here.IsMap() || !here[part].IsDefined()) return false;
      n.reset(here[part]);
    }
    return true;
  }

  const std::string& file_;
  bool input_;
  std::vector<std::string> keys_, paths_;  // paths_: sweep.KEY or sweep.zip.KEY
  std::vector<char> zipped_;
  std::vector<std::vector<YAML::Node>> values_;
};

SweepAxis zip_axis(const YAML::Node& zip_node, AxisReader& reader, const std::string& file) {
  if (!zip_node.IsMap() || zip_node.size() == 0)
    throw SpecError(file, "sweep.zip", "expected a mapping of key paths → lists of one length, varied together");
  SweepAxis zip;
  std::string first;
  for (const auto& z : zip_node) {
    const std::string zkey = z.first.as<std::string>();
    const auto values = reader.values(zkey, z.second, "sweep.zip." + zkey, true);
    if (zip.keys.empty()) {
      zip.points.resize(values.size());
      first = zkey;
    } else if (values.size() != zip.points.size()) {
      throw SpecError(file, "sweep.zip." + zkey,
                      "has " + std::to_string(values.size()) + " values, sweep.zip." + first + " has " +
                          std::to_string(zip.points.size()) + ": zipped lists need one length");
    }
    zip.keys.push_back(zkey);
    for (std::size_t p = 0; p < values.size(); ++p) zip.points[p].push_back(values[p]);
  }
  return zip;
}

}  // namespace

SweepAxes parse_sweep_axes(const YAML::Node& sweep, const std::string& file, bool input) {
  if (!sweep.IsMap()) throw SpecError(file, "sweep", "expected a mapping of key path → list of values");
  if (sweep.size() == 0) throw SpecError(file, "sweep", "is empty: leave it out for a single run");
  SweepAxes out;
  AxisReader reader(file, input);
  for (const auto& kv : sweep) {
    const std::string key = kv.first.as<std::string>();
    if (key == "zip") {
      out.axes.push_back(zip_axis(kv.second, reader, file));
      continue;
    }
    SweepAxis a{{key}, {}};
    for (const auto& v : reader.values(key, kv.second, "sweep." + key, false)) a.points.push_back({v});
    out.axes.push_back(std::move(a));
  }
  reader.refuse_key_set_twice();
  out.keys = reader.keys();
  // The product is checked before it is formed: 64 keys of 2 values wrap a
  // size_t to 0 runs, and 10¹⁰ runs would be expanded one by one for hours.
  for (const auto& a : out.axes) {
    if (a.points.size() > kMaxSweepRuns / out.runs) {
      double runs = 1;
      for (const auto& b : out.axes) runs *= static_cast<double>(b.points.size());
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", runs);
      throw SpecError(file, "sweep",
                      "gives " + std::string(text) + " runs (" + std::to_string(out.axes.size()) +
                          " swept keys), more than " + std::to_string(kMaxSweepRuns) +
                          " in one file: split the sweep over several files");
    }
    out.runs *= a.points.size();
  }
  return out;
}

}  // namespace mm::exp
