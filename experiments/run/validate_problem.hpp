#pragma once
// The checks every problem passes before it is solved, whether it was
// simulated or imported (problem.cpp calls them for both): bad data stops the
// run with a DataError that names where, e.g.
//   input d/: tod is nan at sample 1234 (interval 2, its sample 34)
// so that a NaN, an out-of-map pixel or an interval shorter than the N⁻¹ band
// never reaches PCG as a silent wrong answer.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace mm::exp {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where this process's share of the time domain sits in the whole, for the messages.
struct SampleOrigin {
  std::string source = "simulated data";  // or "input DIR"
  std::size_t first_interval = 0;         // index in the whole of local interval 0
  std::size_t first_sample = 0;           // index in the whole of local sample 0
};

// "sample 1234 (interval 2, its sample 34)" for local sample t, in the
// indices of the whole data set, whichever process meets it.
// interval_begin: (n_intervals + 1) local sample offsets, from 0, ascending.
std::string describe_sample(std::size_t t, std::span<const std::size_t> interval_begin, const SampleOrigin& where);

// A number as the messages print it (six significant digits: 1e+06, 0.5, nan).
std::string message_number(double v);

// Why a first row c_0 … c_λ of an N⁻¹ block cannot be used, "" when it can:
// a lag not finite ("N⁻¹ row lag 3 is nan"), c_0 not > 0, or c_0 outside
// [1e-150, 1e150], where the squares in the solver's inner products over- or
// underflow.
std::string ninv_row_problem(std::span<const double> row);

// rows: (n_intervals) first rows of the N⁻¹ blocks, c_0 … c_λ. Each must fit
// its interval (λ + 1 <= its samples: a band wider than the interval would
// correlate samples that are not there) and be usable (ninv_row_problem).
// lambda_t: the configured λ_T, quoted in the message.
void validate_intervals(std::span<const std::size_t> interval_begin, const std::vector<std::vector<double>>& rows,
                        std::size_t lambda_t, const SampleOrigin& where);

// pixels: (n_samples) HEALPix RING indices, each in [0, 12 nside²), or −1
// (kFlaggedPixel) for a flagged sample.
// first: the share's local index of pixels[0] (a block of an import's share).
void validate_pixels(std::span<const int64_t> pixels, int nside, std::span<const std::size_t> interval_begin,
                     const SampleOrigin& where, std::size_t first = 0);

// tod: (n_samples). qu_weights: (n_samples × 2) cos 2ψ, sin 2ψ interleaved, or
// empty for total intensity. Every value must be finite. first: as for validate_pixels.
void validate_samples(std::span<const double> tod, std::span<const double> qu_weights,
                      std::span<const std::size_t> interval_begin, const SampleOrigin& where, std::size_t first = 0);
// psi_rad: (n_samples) polariser angles, or empty. Every value must be finite.
void validate_angles(std::span<const double> psi_rad, std::span<const std::size_t> interval_begin,
                     const SampleOrigin& where);

// total_samples: over all processes.
void validate_not_empty(std::size_t total_samples, const SampleOrigin& where);

// observed, kept: pixels over all processes before and after the rcond exclusion.
void validate_pixels_left(std::size_t observed, std::size_t kept, double rcond_threshold, const SampleOrigin& where);

}  // namespace mm::exp
