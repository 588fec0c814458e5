#include "experiments/io/import_counts.hpp"

#include <algorithm>
#include <vector>

#include "experiments/io/npy_file.hpp"
#include "solver/pointing.hpp"
#include "solver/weight_pairs.hpp"

namespace mm::exp {

ImportCounts count_import(const InputSpec& in) {
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  ImportCounts c;
  const auto nside = static_cast<std::size_t>(in.nside);
  const std::size_t n_sky = 12 * nside * nside;
  std::vector<unsigned char> seen(n_sky, 0);
  const NpyHeader ph = read_npy_header(in.pixels);
  int64_t previous = 0;
  for (std::size_t b = 0; b < in.samples; b += kBlock)
    for (const int64_t p : read_npy_int(in.pixels, ph, b, std::min(in.samples, b + kBlock))) {
      // A run as P will see it, give or take the pixels a run excludes (their
      // runs merge): an upper bound.
      if (c.pixel_runs == 0 || p != previous) ++c.pixel_runs;
      previous = p;
      if (p >= 0 && static_cast<std::size_t>(p) < n_sky && !seen[static_cast<std::size_t>(p)]) {
        seen[static_cast<std::size_t>(p)] = 1;
        ++c.observed_pixels;
      }
    }
  if (in.n_stokes != 3) return c;
  const NpyHeader wh = read_npy_header(in.weights);
  WeightPairs pairs(Pointing::kMaxWeightPairs);
  for (std::size_t b = 0; b < in.samples && c.weights_tabled; b += kBlock) {
    const std::vector<double> rows = read_npy_f8(in.weights, wh, b, std::min(in.samples, b + kBlock));
    for (std::size_t t = 0; 3 * t + 2 < rows.size() && c.weights_tabled; ++t)
      c.weights_tabled = pairs.index_of({rows[3 * t + 1], rows[3 * t + 2]}).has_value();
  }
  return c;
}

}  // namespace mm::exp
