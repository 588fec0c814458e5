#pragma once
// An error in an experiment description: names the file, the key path, the
// rule broken and the value found, e.g.
//   quickstart.yaml: noise.fknee_hz: must be > 0, got -1
#include <stdexcept>
#include <string>

namespace mm::exp {

class SpecError : public std::runtime_error {
 public:
  SpecError(const std::string& file, const std::string& key_path, const std::string& message)
      : std::runtime_error(compose(file, key_path, message)), file_(file), key_path_(key_path), message_(message) {}
  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  static std::string compose(const std::string& file, const std::string& key, const std::string& msg) {
    std::string s = file.empty() ? "" : file + ": ";
    if (!key.empty()) s += key + ": ";
    return s + msg;
  }
  std::string file_, key_path_, message_;
};

}  // namespace mm::exp
