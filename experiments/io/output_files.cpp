#include "experiments/io/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "experiments/io/fault_injection.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

// Whether name ends in ".tmp." followed by digits (temporary_path's form).
bool is_temporary_name(const std::string& name) {
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at + 5 >= name.size()) return false;
  for (std::size_t i = at + 5; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  return true;
}

// Writes all of data to fd; 0 or the errno of the failed write.
int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void fail_output(const std::string& what, const std::string& path, int err) {
  throw OutputError(path + ": cannot " + what + ": " + std::strerror(err));
}

std::string temporary_path(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

void write_file_atomically(const std::string& path, const std::string& contents) {
  const std::string tmp = temporary_path(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_output("write", path, errno);
  int err = fault_point("write", tmp);
  if (err == 0) err = write_all(fd, contents.data(), contents.size());
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail_output("write", path, err);
  }
  if (const int injected = fault_point("rename", path); injected != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    err = injected != 0 ? injected : errno;
    ::unlink(tmp.c_str());
    fail_output("replace", path, err);
  }
}

void copy_file_atomically(const std::string& from, const std::string& to) {
  const std::string tmp = temporary_path(to);
  std::error_code ec;
  if (const int injected = fault_point("copy", tmp); injected != 0) {
    ec = std::error_code(injected, std::generic_category());
  } else {
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
  }
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail_output("copy " + from + " to it", to, ec.value());
  }
  if (const int injected = fault_point("rename", to); injected != 0 || ::rename(tmp.c_str(), to.c_str()) != 0) {
    const int err = injected != 0 ? injected : errno;
    ::unlink(tmp.c_str());
    fail_output("replace", to, err);
  }
}

void rename_output(const std::string& from, const std::string& to) {
  if (const int injected = fault_point("rename", to); injected != 0) fail_output("rename " + from + " to it", to, injected);
  if (::rename(from.c_str(), to.c_str()) != 0) fail_output("rename " + from + " to it", to, errno);
}

void remove_output(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return;
  if (const int injected = fault_point("remove", path); injected != 0) fail_output("remove", path, injected);
  fs::remove_all(path, ec);
  if (ec) fail_output("remove", path, ec.value());
}

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (is_temporary_name(it->path().filename().string())) {
      remove_output(it->path().string());
      ++removed;
    }
  if (ec) fail_output("read the folder", dir, ec.value());
  return removed;
}

}  // namespace mm::exp
