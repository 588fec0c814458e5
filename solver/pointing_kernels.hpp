#pragma once
// P's IQU products where the weights are tabled and the samples come in runs
// of one pixel (PixelRuns): the kernels Pointing::depoint and point_add use
// then. On AVX-512 CPUs they run as pointing_avx512.hpp's, elsewhere as plain
// loops over the runs; both are bit for bit the sample-by-sample kernels of
// pointing.cpp (the same products and sums in the same order), so a result
// does not depend on which ran.
#include <cstddef>
#include <cstdint>

#include "solver/pixel_runs.hpp"

namespace mm {

// What the kernels read of P.
struct TabledRuns {
  const PixelRuns* runs;
  const uint8_t* pair;   // (n_samples) each sample's index into table
  const double* table;   // (pairs × 2) the distinct cos 2ψ, sin 2ψ
  std::size_t pairs;

  // The three map values run r's samples see: its pixel's, or zeros where
  // the pixel is excluded (−1).
  const double* map_values(const double* map, std::size_t r) const {
    static constexpr double kZeroPixel[3] = {0.0, 0.0, 0.0};
    const int32_t pixel = runs->pixels()[r];
    return pixel >= 0 ? map + 3 * static_cast<std::ptrdiff_t>(pixel) : kZeroPixel;
  }
};

// out[t − begin] = m₀ + c_t m₁ + s_t m₂ at sample t's pixel (0 where it is −1), t in [begin, end).
// map: (n_pixels × 3).
void depoint_runs(const TabledRuns& p, const double* map, std::size_t begin, std::size_t end, double* out);

// map += Pᵀ over samples [begin, end); tod[t − begin] is sample t. Each run's
// I, Q, U sums are made in sample order, then added to its pixel.
void point_add_runs(const TabledRuns& p, const double* tod, std::size_t begin, std::size_t end, double* map);

}  // namespace mm
