#include "experiments/run/validate_problem.hpp"

#include "solver/pointing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mm::exp {

std::string message_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string ninv_row_problem(std::span<const double> row) {
  for (std::size_t k = 0; k < row.size(); ++k)
    if (!std::isfinite(row[k])) return "N⁻¹ row lag " + std::to_string(k) + " is " + message_number(row[k]);
  if (row.empty()) return "empty N⁻¹ row";
  if (!(row[0] > 0)) return "N⁻¹ diagonal c_0 = " + message_number(row[0]) + " must be > 0";
  if (row[0] < 1e-150 || row[0] > 1e150)
    return "N⁻¹ diagonal c_0 = " + message_number(row[0]) +
           " is outside [1e-150, 1e150], where the solver's inner products over- or underflow";
  return "";
}

std::string describe_sample(std::size_t t, std::span<const std::size_t> begin, const SampleOrigin& where) {
  const auto j = static_cast<std::size_t>(std::upper_bound(begin.begin(), begin.end(), t) - begin.begin()) - 1;
  return "sample " + std::to_string(where.first_sample + t) + " (interval " + std::to_string(where.first_interval + j) +
         ", its sample " + std::to_string(t - begin[j]) + ")";
}

void validate_intervals(std::span<const std::size_t> interval_begin, const std::vector<std::vector<double>>& rows,
                        std::size_t lambda_t, const SampleOrigin& where) {
  const std::string& src = where.source;
  if (interval_begin.empty() || interval_begin.front() != 0 || rows.size() + 1 != interval_begin.size())
    throw DataError(src + ": " + std::to_string(rows.size()) + " N⁻¹ rows for " +
                    std::to_string(interval_begin.empty() ? 0 : interval_begin.size() - 1) + " intervals");
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const std::string name = "interval " + std::to_string(where.first_interval + j);
    if (interval_begin[j + 1] < interval_begin[j])
      throw DataError(src + ": " + name + " ends before it begins");
    const std::size_t n = interval_begin[j + 1] - interval_begin[j];
    const auto& row = rows[j];
    if (row.empty()) throw DataError(src + ": " + name + " has an empty N⁻¹ row");
    if (row.size() > n)
      throw DataError(src + ": " + name + " has " + std::to_string(n) + " samples, shorter than its N⁻¹ band of " +
                      std::to_string(row.size()) + " lags (lambda_t = " + std::to_string(lambda_t) + ")");
    if (const std::string why = ninv_row_problem(row); !why.empty()) throw DataError(src + ": " + name + ": " + why);
  }
}

void validate_pixels(std::span<const int64_t> pixels, int nside, std::span<const std::size_t> interval_begin,
                     const SampleOrigin& where, std::size_t first) {
  const int64_t n_pix = 12 * static_cast<int64_t>(nside) * nside;
  for (std::size_t t = 0; t < pixels.size(); ++t)
    if ((pixels[t] < 0 && pixels[t] != kFlaggedPixel) || pixels[t] >= n_pix)
      throw DataError(where.source + ": " + describe_sample(first + t, interval_begin, where) + " has pixel " +
                      std::to_string(pixels[t]) + ", outside the map: [0, " + std::to_string(n_pix) + ") at nside " +
                      std::to_string(nside) + ", or -1 for a flagged sample");
}

void validate_samples(std::span<const double> tod, std::span<const double> qu_weights,
                      std::span<const std::size_t> interval_begin, const SampleOrigin& where, std::size_t first) {
  // Finite but past 1e150, a sample's square (in b and the residual norms)
  // overflows: named here with its sample, not later as a bad solve.
  constexpr double kLargestSample = 1e150;
  for (std::size_t t = 0; t < tod.size(); ++t) {
    if (!std::isfinite(tod[t]))
      throw DataError(where.source + ": tod is " + message_number(tod[t]) + " at " + describe_sample(first + t, interval_begin, where));
    if (std::abs(tod[t]) > kLargestSample)
      throw DataError(where.source + ": tod is " + message_number(tod[t]) + " at " +
                      describe_sample(first + t, interval_begin, where) +
                      ": beyond 1e150 in magnitude, its square overflows the solver's inner products (the TOD's units?)");
  }
  for (std::size_t i = 0; i < qu_weights.size(); ++i)
    if (!std::isfinite(qu_weights[i]))
      throw DataError(where.source + ": pointing weight " + (i % 2 == 0 ? "Q (cos 2ψ)" : "U (sin 2ψ)") + " is " +
                      message_number(qu_weights[i]) + " at " + describe_sample(first + i / 2, interval_begin, where));
  // A polariser's weights are ε (cos 2ψ, sin 2ψ) with an efficiency ε ≤ 1:
  // anything longer is a unit or layout mistake (degrees for radians, IQU
  // columns shifted), which would solve to a wrong map without complaint.
  constexpr double kSlack = 1e-9;  // the rounding of cos and sin
  for (std::size_t t = 0; 2 * t + 1 < qu_weights.size(); ++t) {
    const double q = qu_weights[2 * t], u = qu_weights[2 * t + 1], len2 = q * q + u * u;
    if (len2 > 1 + kSlack)
      throw DataError(where.source + ": pointing weights Q, U = " + message_number(q) + ", " + message_number(u) + " at " +
                      describe_sample(first + t, interval_begin, where) + " have Q² + U² = " + message_number(len2) +
                      " > 1 (a polariser gives ε (cos 2ψ, sin 2ψ) with ε ≤ 1)");
  }
}

void validate_angles(std::span<const double> psi_rad, std::span<const std::size_t> interval_begin,
                     const SampleOrigin& where) {
  for (std::size_t t = 0; t < psi_rad.size(); ++t)
    if (!std::isfinite(psi_rad[t]))
      throw DataError(where.source + ": polariser angle ψ is " + message_number(psi_rad[t]) + " at " +
                      describe_sample(t, interval_begin, where));
}

void validate_not_empty(std::size_t total_samples, const SampleOrigin& where) {
  if (total_samples == 0) throw DataError(where.source + ": no samples: nothing to solve for");
}

void validate_pixels_left(std::size_t observed, std::size_t kept, double rcond_threshold, const SampleOrigin& where) {
  if (kept > 0) return;
  if (observed == 0) throw DataError(where.source + ": no pixel is observed: nothing to solve for");
  throw DataError(where.source + ": no pixel left to solve for: all " + std::to_string(observed) +
                  " observed pixels have rcond below solver.rcond_threshold = " + message_number(rcond_threshold));
}

}  // namespace mm::exp
