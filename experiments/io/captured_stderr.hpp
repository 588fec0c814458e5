#pragma once
// Holds back what a library prints on stderr while a call runs: HEALPix and
// CFITSIO print their error stacks (about 8 lines per failed write, repeated
// per buffer) before throwing, and the suite's one-line message naming the
// file and the OS reason should be the only thing a user reads (issue 31).
// While an object lives, file descriptor 2 points at a temporary file; the
// destructor points it back. text() is what was printed meanwhile.
#include <string>

namespace mm::exp {

class CapturedStderr {
 public:
  CapturedStderr();
  ~CapturedStderr();
  CapturedStderr(const CapturedStderr&) = delete;
  CapturedStderr& operator=(const CapturedStderr&) = delete;

  // What reached stderr since construction (empty if it could not be redirected).
  std::string text() const;

 private:
  int saved_ = -1, capture_ = -1;
};

}  // namespace mm::exp
