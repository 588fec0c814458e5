#include "experiments/run/progress.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mm::exp {

namespace {

// "1 h 02 min", "3 min 05 s", "42 s".
std::string duration_text(double s) {
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld h %02ld min", t / 3600, (t % 3600) / 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ld min %02ld s", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld s", t);
  return buf;
}

}  // namespace

double ProgressLine::log_period_s() {
  const char* env = std::getenv("MAPMAKER_PROGRESS_PERIOD_S");
  if (!env) return 30.0;
  char* end = nullptr;
  const double v = std::strtod(env, &end);
  return end != env && v >= 0 ? v : 30.0;
}

ProgressLine::ProgressLine(ProgressMode mode, int run, int runs, std::string label, double tolerance,
                           int max_iterations)
    : mode_(mode), run_(run), runs_(runs), label_(std::move(label)), tolerance_(tolerance),
      max_iterations_(max_iterations), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressLine::~ProgressLine() {
  if (mode_ == ProgressMode::terminal) std::fprintf(stderr, "\r\033[K");
}

void ProgressLine::on_iteration(int iteration, double rel_residual) {
  if (mode_ == ProgressMode::off) return;
  const auto now = std::chrono::steady_clock::now();
  if (mode_ == ProgressMode::terminal) {
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    std::fprintf(stderr, "\r\033[K[run %d/%d] %s  iter %d  rel.res %.3e", run_, runs_, label_.c_str(), iteration,
                 rel_residual);
    std::fflush(stderr);
    return;
  }
  static const double period = log_period_s();
  if (std::chrono::duration<double>(now - last_).count() < period) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Iterations left at the rate of decrease of log(residual) since the last
  // line (the average since the start before there is one: convergence slows
  // as it goes, and the average would promise the early rate), at the time
  // per iteration of the same window, capped by max_iterations: a plateau
  // makes it an upper bound, not a forecast.
  std::string left = "unknown";
  if (iteration > 0 && rel_residual > 0 && rel_residual < 1 && tolerance_ > 0) {
    // A window where the residual did not fall gives rate ≤ 0: the cap alone bounds it.
    const bool window = logged_iteration_ > 0 && iteration > logged_iteration_ && logged_residual_ > 0;
    const double iters = window ? iteration - logged_iteration_ : iteration;
    const double rate = (window ? std::log(logged_residual_ / rel_residual) : -std::log(rel_residual)) / iters;
    const double per_iteration = (window ? elapsed - logged_elapsed_ : elapsed) / iters;
    double more = rate > 0 ? std::log(rel_residual / tolerance_) / rate : 1e300;
    if (max_iterations_ > 0) more = std::min(more, static_cast<double>(max_iterations_ - iteration));
    left = "about " + duration_text(std::max(0.0, more) * per_iteration);
  }
  logged_iteration_ = iteration;
  logged_residual_ = rel_residual;
  logged_elapsed_ = elapsed;
  spdlog::info("run {}/{} ({}): iteration {}{}, residual {:.3e}, {} elapsed, {} left", run_, runs_, label_, iteration,
               max_iterations_ > 0 ? " of at most " + std::to_string(max_iterations_) : std::string(), rel_residual,
               duration_text(elapsed), left);
}

}  // namespace mm::exp
