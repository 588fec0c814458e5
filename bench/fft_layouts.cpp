#include "bench/fft_layouts.hpp"

#include <fftw3.h>

#include <cmath>
#include <memory>
#include <string>

#include "bench/timer.hpp"

namespace mm::bench {

namespace {

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
using RealArray = std::unique_ptr<double[], FftwFree>;
using ComplexArray = std::unique_ptr<fftw_complex[], FftwFree>;

struct PlanPair {
  fftw_plan forward = nullptr, backward = nullptr;
  PlanPair() = default;
  PlanPair(fftw_plan f, fftw_plan b) : forward(f), backward(b) {}
  PlanPair(const PlanPair&) = delete;
  PlanPair& operator=(const PlanPair&) = delete;
  ~PlanPair() {
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
  }
};

// Seconds per block of a forward + backward pair over `blocks` blocks.
double pair_seconds_per_block(const PlanPair& p, double* keep_bounded, int blocks, int repeats) {
  const Timing t = time_median(
      [&] {
        fftw_execute(p.forward);
        fftw_execute(p.backward);
        *keep_bounded *= 1e-6;
      },
      repeats);
  return t.median_s / blocks;
}

}  // namespace

std::vector<Row> fft_layout_rows(std::size_t L, const std::vector<int>& batches, const Settings& s) {
  const unsigned flags = fftw_planner_flag(s.planning);
  const int n = static_cast<int>(L);
  const double per = 1e9 / static_cast<double>(L);
  std::vector<Row> rows;
  double used = 0;
  for (int h : batches) {
    const auto hs = static_cast<std::size_t>(h);
    RealArray x(fftw_alloc_real(L * hs));
    ComplexArray spec(fftw_alloc_complex((L / 2 + 1) * hs));
    // Plans first: MEASURE planning overwrites the arrays.
    const PlanPair p(fftw_plan_many_dft_r2c(1, &n, h, x.get(), nullptr, 1, n, spec.get(), nullptr, 1, n / 2 + 1, flags),
                     fftw_plan_many_dft_c2r(1, &n, h, spec.get(), nullptr, 1, n / 2 + 1, x.get(), nullptr, 1, n,
                                            flags | FFTW_DESTROY_INPUT));
    for (std::size_t i = 0; i < L * hs; ++i) x[i] = std::sin(0.1 * static_cast<double>(i));
    const double t = pair_seconds_per_block(p, &x[0], h, s.repeats) * per;
    if (h == 1) used = t;
    rows.push_back({"FFT layout", h == 1 ? "r2c + c2r, one block (used)" : "r2c + c2r batched, howmany=" + std::to_string(h),
                    1, L, t, h == 1 ? "" : "one block", h == 1 ? 0 : used});
  }
  {
    ComplexArray c(fftw_alloc_complex(L)), spec(fftw_alloc_complex(L));
    const PlanPair p(fftw_plan_dft_1d(n, c.get(), spec.get(), FFTW_FORWARD, flags),
                     fftw_plan_dft_1d(n, spec.get(), c.get(), FFTW_BACKWARD, flags | FFTW_DESTROY_INPUT));
    for (std::size_t i = 0; i < L; ++i) {
      c[i][0] = std::sin(0.1 * static_cast<double>(i));
      c[i][1] = std::cos(0.3 * static_cast<double>(i));
    }
    rows.push_back({"FFT layout", "two real blocks in one c2c pair", 1, L,
                    pair_seconds_per_block(p, &c[0][0], 2, s.repeats) * per, "one block", used});
  }
  return rows;
}

}  // namespace mm::bench
