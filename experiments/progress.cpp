#include "experiments/progress.hpp"

#include <cstdio>

namespace mm::exp {

ProgressLine::ProgressLine(bool enabled, int run, int runs, std::string label)
    : enabled_(enabled), run_(run), runs_(runs), label_(std::move(label)) {}

ProgressLine::~ProgressLine() {
  if (enabled_) std::fprintf(stderr, "\r\033[K");
}

void ProgressLine::on_iteration(int iteration, double rel_residual) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  std::fprintf(stderr, "\r\033[K[run %d/%d] %s  iter %d  rel.res %.3e", run_, runs_, label_.c_str(), iteration,
               rel_residual);
  std::fflush(stderr);
}

}  // namespace mm::exp
