#include "experiments/io/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "experiments/run/memory_guard.hpp"  // ResourceError

namespace mm::exp {

namespace {
std::string read_holder(int fd) {
  char buf[256] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "another process" : s;
}
}  // namespace

FolderLock FolderLock::acquire(const std::string& dir, const std::string& command) {
  std::filesystem::create_directories(dir);
  const std::string path = (std::filesystem::path(dir) / ".lock").string();
  // The lock is truncated and written below: never through a symbolic link
  // (O_NOFOLLOW), which would be a user's file (issue 31), nor into something
  // that is not a plain file (O_NONBLOCK keeps a FIFO from blocking the
  // open). A second hard link is not refused: the staging of a new result
  // links the lock into the staging folder (output_staging.cpp), and a run
  // killed then leaves that link until the next run removes it.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == ELOOP)
      throw std::runtime_error("the folder lock " + path +
                               " is a symbolic link; the lock must be a plain file of its own: remove the link");
    throw std::runtime_error("cannot open the folder lock " + path + ": " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error("the folder lock " + path + " is not a plain file; the lock must be a plain file: remove it");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_holder(fd);
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw ResourceError(dir + " is in use by " + holder +
                          ": one writer per folder; wait for it to end, or write elsewhere (--out)");
    throw std::runtime_error("cannot lock " + path + ": " + std::strerror(err));
  }
  // The holder's line, for a second writer's message.
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  const std::string line = "process " + std::to_string(::getpid()) + " (mapmaker " + command + " since " + when + ")\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error("cannot write the folder lock " + path + ": " + std::strerror(err));
  }
  return FolderLock(fd);
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace mm::exp
