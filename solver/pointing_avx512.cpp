#include "solver/pointing_avx512.hpp"

#include <immintrin.h>

#include <algorithm>

#include "solver/check.hpp"

#define MM_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl")))

namespace mm::avx512 {

bool available() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512vl");
  return yes;
}

MM_AVX512 void depoint_runs(const TabledRuns& p, const double* map, std::size_t begin, std::size_t end,
                            double* out) {
  MM_ASSERT(p.pairs <= kMaxPairs, "weight table too large for the AVX-512 kernel");
  alignas(64) double tc[kMaxPairs] = {}, ts[kMaxPairs] = {};
  for (std::size_t k = 0; k < p.pairs; ++k) {
    tc[k] = p.table[2 * k];
    ts[k] = p.table[2 * k + 1];
  }
  const __m512d cos_table = _mm512_load_pd(tc), sin_table = _mm512_load_pd(ts);
  const uint32_t* start = p.runs->starts();
  for (std::size_t r = p.runs->run_of(begin); start[r] < end; ++r) {
    const std::size_t t0 = std::max<std::size_t>(start[r], begin), t1 = std::min<std::size_t>(start[r + 1], end);
    const double* mp = p.map_values(map, r);
    // The run's value for each pair, (m₀ + c_k·m₁) + s_k·m₂ in the scalar
    // order, formed once; each sample then picks its pair's lane.
    const __m512d m0 = _mm512_set1_pd(mp[0]), m1 = _mm512_set1_pd(mp[1]), m2 = _mm512_set1_pd(mp[2]);
    const __m512d values =
        _mm512_add_pd(_mm512_add_pd(m0, _mm512_mul_pd(cos_table, m1)), _mm512_mul_pd(sin_table, m2));
    for (std::size_t t = t0; t < t1; t += 16) {  // one step for all but the longest runs
      double* o = out + (t - begin);
      if (t + 16 <= end) {
        // All 16 lanes stored: those past the run's end hold values that the
        // runs after it, written later, overwrite. No mask to form, and every
        // lane read and written lies inside the window.
        // (The maskz forms with every lane on: the plain ones start from an
        // undefined register, which GCC 12 reports as uninitialised.)
        const __m128i k16 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p.pair + t));
        const __m512i k_lo = _mm512_maskz_cvtepu8_epi64(0xFF, k16);
        const __m512i k_hi = _mm512_maskz_cvtepu8_epi64(0xFF, _mm_srli_si128(k16, 8));
        _mm512_storeu_pd(o, _mm512_maskz_permutexvar_pd(0xFF, k_lo, values));
        _mm512_storeu_pd(o + 8, _mm512_maskz_permutexvar_pd(0xFF, k_hi, values));
        continue;
      }
      // The window's last 16 samples: only the run's lanes, read and written.
      const std::size_t n = t1 - t;
      const auto lanes = static_cast<__mmask16>(n >= 16 ? 0xFFFFu : (1u << n) - 1);
      const __m128i k16 = _mm_maskz_loadu_epi8(lanes, p.pair + t);
      const __m512i k_lo = _mm512_maskz_cvtepu8_epi64(0xFF, k16);
      const __m512i k_hi = _mm512_maskz_cvtepu8_epi64(0xFF, _mm_srli_si128(k16, 8));
      _mm512_mask_storeu_pd(o, static_cast<__mmask8>(lanes), _mm512_maskz_permutexvar_pd(0xFF, k_lo, values));
      _mm512_mask_storeu_pd(o + 8, static_cast<__mmask8>(lanes >> 8), _mm512_maskz_permutexvar_pd(0xFF, k_hi, values));
    }
  }
}

MM_AVX512 void point_add_runs(const TabledRuns& p, const double* tod, std::size_t begin, std::size_t end,
                              double* map) {
  MM_ASSERT(p.pairs <= kMaxPairs, "weight table too large for the AVX-512 kernel");
  // (1, c, s, 0) of each pair: y times it gives the sample's I, Q, U terms
  // (y·1 is y exactly, c·y is the scalar's product).
  alignas(32) double quad[4 * kMaxPairs] = {};
  for (std::size_t k = 0; k < p.pairs; ++k) {
    quad[4 * k] = 1.0;
    quad[4 * k + 1] = p.table[2 * k];
    quad[4 * k + 2] = p.table[2 * k + 1];
  }
  const uint32_t* start = p.runs->starts();
  const int32_t* pixel = p.runs->pixels();
  for (std::size_t r = p.runs->run_of(begin); start[r] < end; ++r) {
    const std::size_t t0 = std::max<std::size_t>(start[r], begin), t1 = std::min<std::size_t>(start[r + 1], end);
    __m256d a = _mm256_setzero_pd();
    for (std::size_t t = t0; t < t1; ++t)
      a = _mm256_add_pd(a, _mm256_mul_pd(_mm256_set1_pd(tod[t - begin]), _mm256_load_pd(quad + 4 * p.pair[t])));
    if (pixel[r] < 0) continue;
    double* mp = map + 3 * static_cast<std::ptrdiff_t>(pixel[r]);
    alignas(32) double sums[4];
    _mm256_store_pd(sums, a);
    mp[0] += sums[0];
    mp[1] += sums[1];
    mp[2] += sums[2];
  }
}

}  // namespace mm::avx512
