#include "solver/fft_plans.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace mm {

namespace {
// FFTW's planner and wisdom are process-global; every plan cache shares this lock.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

// Writes the process's wisdom to a file of its own beside `file`, then renames
// it over `file`. Under MPI every process of a run ends its plan cache at
// about the same time: written in place, their exports would interleave and
// leave a file the next run refuses; renamed, the last one wins whole.
void export_wisdom_atomically(const std::string& file) {
  const std::string tmp = file + ".tmp." + std::to_string(::getpid());
  if (fftw_export_wisdom_to_filename(tmp.c_str()) == 0 || std::rename(tmp.c_str(), file.c_str()) != 0)
    std::remove(tmp.c_str());  // a wisdom file that cannot be written costs planning time, not results
}
}  // namespace

FftBuffer::FftBuffer(std::size_t n)
    : n_(n),
      real_(fftw_alloc_real(n)),
      spectrum_(fftw_alloc_complex(n / 2 + 1)) {
  if (!real_ || !spectrum_) throw std::bad_alloc();
}

FftBuffer::FftBuffer(FftBuffer&& o) noexcept
    : n_(std::exchange(o.n_, 0)), real_(std::exchange(o.real_, nullptr)), spectrum_(std::exchange(o.spectrum_, nullptr)) {}

FftBuffer& FftBuffer::operator=(FftBuffer&& o) noexcept {
  std::swap(n_, o.n_);
  std::swap(real_, o.real_);
  std::swap(spectrum_, o.spectrum_);
  return *this;
}

FftBuffer::~FftBuffer() {
  fftw_free(real_);
  fftw_free(spectrum_);
}

std::string to_string(FftPlanning p) {
  switch (p) {
    case FftPlanning::estimate: return "estimate";
    case FftPlanning::measure: return "measure";
    case FftPlanning::patient: return "patient";
  }
  return "?";
}

FftPlanning fft_planning_from_string(const std::string& s) {
  if (s == "estimate") return FftPlanning::estimate;
  if (s == "measure") return FftPlanning::measure;
  if (s == "patient") return FftPlanning::patient;
  throw std::invalid_argument("expected estimate | measure | patient, got \"" + s + "\"");
}

unsigned fftw_planner_flag(FftPlanning p) {
  switch (p) {
    case FftPlanning::estimate: return FFTW_ESTIMATE;
    case FftPlanning::measure: return FFTW_MEASURE;
    case FftPlanning::patient: return FFTW_PATIENT;
  }
  return FFTW_ESTIMATE;
}

FftPlanCache::FftPlanCache(FftPlanning planning, std::string wisdom_file)
    : planning_(planning), wisdom_file_(std::move(wisdom_file)) {
  if (wisdom_file_.empty()) return;
  // The file is rewritten when the cache ends: refuse what is not wisdom
  // (or not a file) now, before anything of the user's could be overwritten.
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(wisdom_file_, ec);
  if (fs::exists(st)) {
    if (!fs::is_regular_file(st))
      throw std::runtime_error("solver.fft_wisdom: " + wisdom_file_ + " is not a regular file (a wisdom file is written there)");
    std::lock_guard lock(planner_mutex());
    if (fs::file_size(wisdom_file_, ec) > 0 && fftw_import_wisdom_from_filename(wisdom_file_.c_str()) == 0)
      throw std::runtime_error("solver.fft_wisdom: " + wisdom_file_ +
                               " is not FFTW wisdom: refusing to overwrite it (choose a new file, or remove this one)");
  }  // a missing file is fine: it is created
}

FftPlanCache::~FftPlanCache() {
  std::lock_guard lock(planner_mutex());
  if (!wisdom_file_.empty() && planning_ != FftPlanning::estimate) export_wisdom_atomically(wisdom_file_);
  for (auto& [n, p] : plans_) {
    fftw_destroy_plan(p.forward);
    fftw_destroy_plan(p.backward);
  }
}

const FftPlanCache::Plans& FftPlanCache::get(std::size_t n) {
  if (auto it = plans_.find(n); it != plans_.end()) return it->second;
  std::lock_guard lock(planner_mutex());
  const unsigned flags = fftw_planner_flag(planning_);
  // MEASURE and PATIENT overwrite the arrays it plans with, so plan on scratch buffers of
  // the same alignment as every FftBuffer.
  FftBuffer scratch(n);
  const int len = static_cast<int>(n);
  Plans p{fftw_plan_dft_r2c_1d(len, scratch.real(), scratch.spectrum(), flags),
          fftw_plan_dft_c2r_1d(len, scratch.spectrum(), scratch.real(), flags | FFTW_DESTROY_INPUT)};
  if (!p.forward || !p.backward) throw std::runtime_error("FFTW could not plan a real transform of length " + std::to_string(n));
  return plans_.emplace(n, p).first->second;
}

}  // namespace mm
