#pragma once
// The export layout's arrays (docs/data_format.md) turned into the parts of a
// TimeDomain, with their checks: shared by the import (problem_import.cpp)
// and the Python module (python/), so that both refuse the same data with the
// same messages.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "experiments/run/validate_problem.hpp"

namespace mm::exp {

// bounds: (K × 2) [begin, end) of each interval, which must tile
// [start, start + n_samples) in order. Returns the (K + 1) offsets from 0.
// first_interval: index in the whole of row 0, for the message. Throws DataError.
std::vector<std::size_t> interval_offsets(std::span<const int64_t> bounds, std::size_t n_samples,
                                          const std::string& source, int64_t start = 0, std::size_t first_interval = 0);

// weights: (n_samples × n_stokes) the rows of P, 1 (cos 2ψ, sin 2ψ). The I
// weight must be exactly 1 (a gain belongs in the TOD's calibration). Returns
// (n_samples × 2) cos 2ψ, sin 2ψ interleaved, or nothing for n_stokes 1.
// first: the share's local index of row 0, for the messages (an import reads
// the weights block by block and never holds the n_stokes-wide array whole).
std::vector<double> qu_weights_from_rows(std::span<const double> weights, int n_stokes,
                                         std::span<const std::size_t> interval_begin, const SampleOrigin& where,
                                         std::size_t first = 0);

// rows: (K × width) first rows of N⁻¹ as stored, padded with zeros beyond a
// short interval's band (min(λ_T, n − 1), inverse_noise.hpp). Those zero lags
// are dropped; a non-zero one is kept, for validate_intervals to report.
std::vector<std::vector<double>> band_rows(std::span<const double> rows, std::size_t width,
                                           std::span<const std::size_t> interval_begin);

}  // namespace mm::exp
