#pragma once
// One writer per results or export folder: an exclusive flock on DIR/.lock,
// held while the object lives and released by the kernel if the process dies,
// so a crash never leaves a stale lock. The file names its holder (process id,
// command, start time) for the refusal's message.
#include <string>

namespace mm::exp {

class FolderLock {
 public:
  // Creates dir if needed and takes its lock, or throws ResourceError
  // "DIR is in use by process PID (COMMAND since TIME): …" at once if another
  // process holds it, or std::runtime_error naming the file and the OS reason.
  static FolderLock acquire(const std::string& dir, const std::string& command);

  FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  ~FolderLock();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace mm::exp
