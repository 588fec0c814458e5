#pragma once
// Parsing a YAML text the suite is handed (an experiment file, a --set
// value, an export's manifest) into one tree that lookups can trust: one
// document, no key given twice, no alias cycle, no alias bomb (issue 31).
// yaml-cpp alone keeps every pair of a mapping while lookups see only the
// first, and follows a self-referencing alias for ever.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace mm::exp {

// "noise.fknee_hz" → {"noise", "fknee_hz"}; an empty part stays (".x" → {"", "x"}).
std::vector<std::string> split_path(const std::string& path);

// A node as the user wrote it: a scalar's text, a list or mapping in flow style.
std::string scalar_text(const YAML::Node& n);

// The most lists and mappings a tree may hold with its aliases expanded: a
// real description holds a few hundred; a "billion laughs" of nested aliases
// would hold 10⁹ and take minutes and gigabytes before any other check.
constexpr std::size_t kMaxExpandedNodes = 1'000'000;

// Throws SpecError(file, key path, …) for a key given twice (naming both
// lines), a key that is a list or mapping, an alias to a node containing it,
// or more than kMaxExpandedNodes nodes. path prefixes the key paths named.
void check_yaml_tree(const YAML::Node& root, const std::string& file, const std::string& path = "");

// text parsed as one YAML document and checked as above; an empty text is a
// null node. A syntax error is a SpecError naming its line; a second
// document (a "---" separator) is refused, as it would be silently ignored.
YAML::Node parse_yaml_document(const std::string& text, const std::string& file, const std::string& what);

}  // namespace mm::exp
