#pragma once
// Assertions that carry their location. A failed MM_ASSERT is a bug in this
// code (not bad input) and throws std::logic_error naming file and line.
#include <sstream>
#include <stdexcept>
#include <string>

namespace mm::detail {
[[noreturn]] inline void assert_failed(const char* expr, const char* file, int line, const std::string& msg) {
  std::ostringstream os;
  os << file << ":" << line << ": assertion `" << expr << "` failed";
  if (!msg.empty()) os << ": " << msg;
  throw std::logic_error(os.str());
}
}  // namespace mm::detail

#define MM_ASSERT(cond, msg)                                                      \
  do {                                                                            \
    if (!(cond)) ::mm::detail::assert_failed(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
