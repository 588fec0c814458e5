#include "experiments/io/captured_stderr.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace mm::exp {

CapturedStderr::CapturedStderr() {
  std::fflush(stderr);
  std::cerr.flush();
  std::FILE* f = std::tmpfile();  // removed when closed
  if (!f) return;                  // nothing held back: the library's text shows, the message still follows
  capture_ = ::dup(::fileno(f));
  std::fclose(f);
  saved_ = capture_ >= 0 ? ::dup(STDERR_FILENO) : -1;
  if (saved_ < 0 || ::dup2(capture_, STDERR_FILENO) < 0) {
    if (saved_ >= 0) ::close(saved_);
    if (capture_ >= 0) ::close(capture_);
    saved_ = capture_ = -1;
  }
}

CapturedStderr::~CapturedStderr() {
  if (saved_ < 0) return;
  std::fflush(stderr);
  std::cerr.flush();
  ::dup2(saved_, STDERR_FILENO);
  ::close(saved_);
  ::close(capture_);
}

std::string CapturedStderr::text() const {
  if (capture_ < 0) return "";
  std::fflush(stderr);
  std::cerr.flush();
  std::string s;
  char buf[4096];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(capture_, buf, sizeof buf, at);
    if (n <= 0) break;
    s.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
  return s;
}

}  // namespace mm::exp
