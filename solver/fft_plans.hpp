#pragma once
// FFTW plans for real transforms, made once per distinct length and reused by
// every Toeplitz block of that length. Planning is not thread-safe: all plans
// are made during set-up, executions (new-array execute on per-thread buffers)
// may then run concurrently.
#include <fftw3.h>

#include <cstddef>
#include <map>
#include <string>

namespace mm {

// FFTW planner effort. measure and patient time candidate plans (seconds to
// a minute per length for patient); their wisdom is kept on disk so that a
// machine pays it once. On case 1, patient's plans make a PCG iteration
// 11 % faster than measure's (docs/performance.md, "FFTW planner effort").
enum class FftPlanning { estimate, measure, patient };
std::string to_string(FftPlanning p);
// Throws std::invalid_argument naming the accepted values.
FftPlanning fft_planning_from_string(const std::string& s);
// The FFTW planner flag of each effort.
unsigned fftw_planner_flag(FftPlanning p);

// A real buffer of length n and a complex one of length n/2 + 1, aligned as
// FFTW's planner assumes.
class FftBuffer {
 public:
  FftBuffer() = default;
  explicit FftBuffer(std::size_t n);
  FftBuffer(const FftBuffer&) = delete;
  FftBuffer& operator=(const FftBuffer&) = delete;
  FftBuffer(FftBuffer&& o) noexcept;
  FftBuffer& operator=(FftBuffer&& o) noexcept;
  ~FftBuffer();

  std::size_t length() const { return n_; }
  double* real() const { return real_; }
  fftw_complex* spectrum() const { return spectrum_; }

 private:
  std::size_t n_ = 0;
  double* real_ = nullptr;
  fftw_complex* spectrum_ = nullptr;
};

class FftPlanCache {
 public:
  struct Plans {
    fftw_plan forward;   // r2c, length n
    fftw_plan backward;  // c2r, length n (destroys its input)
  };

  // wisdom_file: read before planning and written back on destruction when
  // planning is `measure` or `patient` (replaced whole, so that the processes
  // of an MPI run may share one file), so those plans are made once per
  // machine. Empty: none.
  explicit FftPlanCache(FftPlanning planning = FftPlanning::estimate, std::string wisdom_file = {});
  FftPlanCache(const FftPlanCache&) = delete;
  FftPlanCache& operator=(const FftPlanCache&) = delete;
  ~FftPlanCache();

  const Plans& get(std::size_t n);
  FftPlanning planning() const { return planning_; }

 private:
  FftPlanning planning_;
  std::string wisdom_file_;
  std::map<std::size_t, Plans> plans_;
};

}  // namespace mm
