#include "experiments/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace mm::exp {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

std::string size_problem(std::uintmax_t size, std::uintmax_t max_bytes) {
  if (size <= max_bytes) return "";
  char text[96];
  std::snprintf(text, sizeof text, "is %.1f MB, more than the %.1f MB such a file may have",
                static_cast<double>(size) / 1e6, static_cast<double>(max_bytes) / 1e6);
  return text;
}

}  // namespace

std::string input_file_problem(const std::string& path, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT ? std::string("no such file") : std::string("cannot be read: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return std::string("is ") + kind_of(st.st_mode) + ", not a regular file";
  // O_NONBLOCK: a path swapped for a FIFO between stat and open does not hang the open.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::string("cannot be read: ") + std::strerror(errno);
  ::close(fd);
  return size_problem(static_cast<std::uintmax_t>(st.st_size), max_bytes);
}

std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, std::string& why) {
  // Opened once; its descriptor is then checked and read. Where it cannot be
  // opened, input_file_problem says why as for every input ("no such file",
  // "is a socket, …", the OS reason).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    why = input_file_problem(path, max_bytes);
    if (why.empty()) why = std::string("cannot be read: ") + std::strerror(err);
    return "";
  }
  struct stat st {};
  std::string text;
  if (::fstat(fd, &st) != 0) why = std::string("cannot be read: ") + std::strerror(errno);
  else if (!S_ISREG(st.st_mode)) why = std::string("is ") + kind_of(st.st_mode) + ", not a regular file";
  else why = size_problem(static_cast<std::uintmax_t>(st.st_size), max_bytes);
  char buf[65536];
  while (why.empty()) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      why = std::string("cannot be read: ") + std::strerror(errno);
    } else if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      why = size_problem(text.size() + static_cast<std::size_t>(n), max_bytes);  // grew while read
    } else {
      text.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return why.empty() ? text : std::string();
}

}  // namespace mm::exp
