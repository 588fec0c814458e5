#include "experiments/run/time_domain_arrays.hpp"

#include <algorithm>
#include <cstdio>

#include "experiments/io/tsv_table.hpp"

namespace mm::exp {

std::vector<std::size_t> interval_offsets(std::span<const int64_t> bounds, std::size_t n_samples,
                                          const std::string& source, int64_t start, std::size_t first_interval) {
  // [start, e_0), [e_0, e_1), …, ending at start + n_samples.
  const std::size_t k = bounds.size() / 2;
  const auto end = start + static_cast<int64_t>(n_samples);
  std::vector<std::size_t> begin{0};
  int64_t at = start;
  for (std::size_t j = 0; j < k; ++j) {
    const int64_t b = bounds[2 * j], e = bounds[2 * j + 1];
    if (b != at || e < b || e > end)
      throw DataError(source + ": intervals row " + std::to_string(first_interval + j) + " is [" + std::to_string(b) +
                      ", " + std::to_string(e) + "): the intervals must tile [" + std::to_string(start) + ", " +
                      std::to_string(end) + ") in order, this one starting at " + std::to_string(at));
    // An empty interval has no noise model to build (inverse_noise_row: empty interval).
    if (e == b)
      throw DataError(source + ": intervals row " + std::to_string(first_interval + j) + " is [" + std::to_string(b) +
                      ", " + std::to_string(e) + "), empty: a stationary interval needs at least one sample (drop the row)");
    at = e;
    begin.push_back(static_cast<std::size_t>(e - start));
  }
  if (at != end)
    throw DataError(source + ": the intervals end at sample " + std::to_string(at) + ", tod has " +
                    std::to_string(n_samples) + " samples" +
                    (start == 0 ? std::string() : " from sample " + std::to_string(start)));
  return begin;
}

std::vector<double> qu_weights_from_rows(std::span<const double> rows, int n_stokes,
                                         std::span<const std::size_t> interval_begin, const SampleOrigin& where,
                                         std::size_t first) {
  const auto ns = static_cast<std::size_t>(n_stokes);
  const std::size_t n = rows.size() / ns;
  // P's I entry is 1 by construction (pointing.hpp).
  for (std::size_t t = 0; t < n; ++t)
    if (rows[t * ns] != 1.0) {
      // 17 digits: 1 + 1e-12 must not print as "1".
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", rows[t * ns]);
      throw DataError(where.source + ": pointing weight I is " + value + " at " +
                      describe_sample(first + t, interval_begin, where) + ": this solver takes I weights of exactly 1");
    }
  std::vector<double> qu(ns == 3 ? 2 * n : 0);
  for (std::size_t t = 0; ns == 3 && t < n; ++t) {
    qu[2 * t] = rows[3 * t + 1];
    qu[2 * t + 1] = rows[3 * t + 2];
  }
  return qu;
}

std::vector<std::vector<double>> band_rows(std::span<const double> rows, std::size_t width,
                                           std::span<const std::size_t> interval_begin) {
  std::vector<std::vector<double>> out;
  for (std::size_t j = 0; j + 1 < interval_begin.size(); ++j) {
    const std::size_t n = interval_begin[j + 1] - interval_begin[j];
    std::size_t keep = width;
    while (keep > std::max<std::size_t>(n, 1) && rows[j * width + keep - 1] == 0.0) --keep;
    out.emplace_back(rows.begin() + static_cast<long>(j * width), rows.begin() + static_cast<long>(j * width + keep));
  }
  return out;
}

}  // namespace mm::exp
