#include "experiments/spec/yaml_section.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace mm::exp {

namespace {
template <class T>
const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint64_t>) return "an integer";
  else if constexpr (std::is_same_v<T, double>) return "a number";
  else return "a string";
}

std::string show(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}
}  // namespace

YamlSection::YamlSection(YAML::Node node, std::string path, std::string file)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    throw SpecError(file_, path_, "expected a mapping of keys, got " + show(node_));
}

bool YamlSection::has(const std::string& key) const {
  known_.insert(key);
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

namespace {
// Whether t is an integer as YAML 1.2 writes one: decimal, or hexadecimal
// (0x…) and octal (0o…), with an optional sign, whatever its size.
bool integer_text(const std::string& t) {
  const std::size_t digits_from = !t.empty() && (t[0] == '-' || t[0] == '+') ? 1 : 0;
  const bool prefixed = t.size() > digits_from + 2 && t[digits_from] == '0' &&
                        (t[digits_from + 1] == 'x' || t[digits_from + 1] == 'o');
  const char* digits = prefixed ? (t[digits_from + 1] == 'x' ? "0123456789abcdefABCDEF" : "01234567") : "0123456789";
  const std::size_t body = digits_from + (prefixed ? 2 : 0);
  return t.size() > body && t.find_first_not_of(digits, body) == std::string::npos;
}
}  // namespace

template <class T>
T YamlSection::get(const std::string& key, T fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = node_[key];
  if (!v.IsScalar()) fail(key, std::string("expected ") + type_name<T>() + ", got " + show(v));
  try {
    if constexpr (std::is_same_v<T, uint64_t>) {
      // yaml-cpp would wrap "-1" around; reject a sign explicitly ("-0" is 0).
      const std::string& t = v.Scalar();
      if (!t.empty() && t[0] == '-') {
        if (t.size() > 1 && t.find_first_not_of('0', 1) == std::string::npos) return T{0};
        throw YAML::BadConversion(v.Mark());
      }
    }
    T out = v.as<T>();
    if constexpr (std::is_same_v<T, double>) {
      if (!std::isfinite(out)) fail(key, "must be a finite number, got " + v.Scalar());
    }
    return out;
  } catch (const YAML::BadConversion&) {
    if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint64_t>) {
      // An integer that does not fit is out of range, not "not an integer".
      const std::string& t = v.Scalar();
      if (integer_text(t)) {
        if (std::is_same_v<T, uint64_t> && t[0] == '-') fail(key, "must be >= 0, got " + t);
        fail(key, "out of range: at most " + std::to_string(std::numeric_limits<T>::max()) +
                      (std::is_same_v<T, int> ? ", at least " + std::to_string(std::numeric_limits<int>::min()) : "") +
                      ", got " + t);
      }
    }
    if constexpr (std::is_same_v<T, double>) {
      // A number beyond a double's range (1e400) is a number, out of range.
      const std::string& t = v.Scalar();
      char* end = nullptr;
      errno = 0;
      std::strtod(t.c_str(), &end);
      if (!t.empty() && end == t.c_str() + t.size() && errno == ERANGE)
        fail(key, "out of range of a double (magnitudes from about 2.2e-308 to 1.8e308, or 0), got " + t);
    }
    fail(key, std::string("expected ") + type_name<T>() + ", got " + show(v));
  }
}

template bool YamlSection::get<bool>(const std::string&, bool);
template int YamlSection::get<int>(const std::string&, int);
template uint64_t YamlSection::get<uint64_t>(const std::string&, uint64_t);
template double YamlSection::get<double>(const std::string&, double);
template std::string YamlSection::get<std::string>(const std::string&, std::string);

std::vector<double> YamlSection::number_list(const std::string& key, std::vector<double> fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = node_[key];
  if (v.IsScalar()) return {get<double>(key, 0.0)};
  if (!v.IsSequence() || v.size() == 0) fail(key, "expected a number or a non-empty list of numbers, got " + show(v));
  std::vector<double> out;
  for (const auto& item : v) {
    try {
      if (!item.IsScalar()) throw YAML::BadConversion(item.Mark());
      out.push_back(item.as<double>());
    } catch (const YAML::BadConversion&) {
      fail(key, "expected a number or a non-empty list of numbers, got " + show(v));
    }
    if (!std::isfinite(out.back())) fail(key, "must be finite numbers, got " + show(v));
  }
  return out;
}

YamlSection YamlSection::section(const std::string& key) {
  known_.insert(key);
  return YamlSection(node_.IsMap() ? node_[key] : YAML::Node(), path_of(key), file_);
}

YAML::Node YamlSection::raw(const std::string& key) {
  known_.insert(key);
  return node_.IsMap() ? node_[key] : YAML::Node();
}

double YamlSection::positive(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v > 0)) fail(key, "must be > 0, got " + node_[key].Scalar());
  return v;
}

double YamlSection::non_negative(const std::string& key, double fallback) {
  const double v = get<double>(key, fallback);
  if (!(v >= 0)) fail(key, "must be >= 0, got " + node_[key].Scalar());
  return v;
}

int YamlSection::int_at_least(const std::string& key, int fallback, int minimum) {
  int v = fallback;
  try {
    v = get<int>(key, fallback);
  } catch (const SpecError&) {
    // An integer beyond an int: the key's own range, not the int's.
    if (const std::string t = node_[key].Scalar(); integer_text(t))
      fail(key, "must be an integer from " + std::to_string(minimum) + " to " +
                    std::to_string(std::numeric_limits<int>::max()) + ", got " + t);
    throw;
  }
  if (v < minimum) fail(key, "must be >= " + std::to_string(minimum) + ", got " + std::to_string(v));
  return v;
}

std::string YamlSection::one_of(const std::string& key, std::string fallback, const std::vector<std::string>& allowed) {
  const std::string v = get<std::string>(key, std::move(fallback));
  for (const auto& a : allowed)
    if (v == a) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  fail(key, "expected " + list + ", got \"" + v + "\"");
}

void YamlSection::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (known_.count(key)) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    throw SpecError(file_, path_of(key), "unknown key (this section accepts: " + list + ")");
  }
}

}  // namespace mm::exp
