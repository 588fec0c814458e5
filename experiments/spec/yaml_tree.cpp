#include "experiments/spec/yaml_tree.hpp"

#include <sstream>
#include <utility>
#include <vector>

#include "experiments/spec/spec_error.hpp"

namespace mm::exp {

namespace {

// The walk's state: the nodes from the root down to the current one (an alias
// to one of them is a cycle, which any walk would follow for ever) and the
// nodes visited so far, aliases expanded.
struct TreeWalk {
  std::vector<YAML::Node> ancestors;
  std::size_t visited = 0;
};

void walk_tree(const YAML::Node& node, const std::string& file, const std::string& path, TreeWalk& walk) {
  if (!node.IsSequence() && !node.IsMap()) return;
  const std::string at = "line " + std::to_string(node.Mark().line + 1);
  for (const auto& a : walk.ancestors)
    if (a.is(node))
      throw SpecError(file, path, at + ": an alias refers to a list or mapping that contains it (a cycle)");
  if (++walk.visited > kMaxExpandedNodes)
    throw SpecError(file, path, at + ": with its aliases expanded the file holds more than " +
                                    std::to_string(kMaxExpandedNodes) + " lists and mappings (aliases nested in aliases?)");
  walk.ancestors.push_back(node);
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) walk_tree(node[i], file, path, walk);
    walk.ancestors.pop_back();
    return;
  }
  std::vector<std::pair<std::string, int>> seen;  // key, line (1-based)
  for (const auto& kv : node) {
    const int line = kv.first.Mark().line + 1;
    // A list or mapping as a key (YAML's "? [a, b]"): no key path can name it.
    if (!kv.first.IsScalar())
      throw SpecError(file, path, "line " + std::to_string(line) + ": a key must be a plain name, got a " +
                                      (kv.first.IsSequence() ? "list" : "mapping"));
    const std::string key = kv.first.Scalar();
    const std::string where = path.empty() ? key : path + "." + key;
    for (const auto& [k, l] : seen)
      if (!key.empty() && k == key)
        throw SpecError(file, where,
                        (l == line ? "given twice, on line " + std::to_string(l)
                                   : "given twice, on lines " + std::to_string(l) + " and " + std::to_string(line)) +
                            ": keep one");
    seen.emplace_back(key, line);
    walk_tree(kv.second, file, where, walk);
  }
  walk.ancestors.pop_back();
}

}  // namespace

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  return parts;
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

void check_yaml_tree(const YAML::Node& root, const std::string& file, const std::string& path) {
  TreeWalk walk;
  walk_tree(root, file, path, walk);
}

YAML::Node parse_yaml_document(const std::string& text, const std::string& file, const std::string& what) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw SpecError(file, "", "not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (documents.size() > 1)
    throw SpecError(file, "", std::to_string(documents.size()) + " YAML documents (--- separators): " + what +
                                  " holds one");
  YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
  check_yaml_tree(root, file);
  return root;
}

}  // namespace mm::exp
