#include "solver/pointing_builder.hpp"

#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace mm {

PointingBuilder::PointingBuilder(int n_stokes, int64_t n_sky_pixels, WeightStorage storage,
                                 std::size_t expected_samples)
    : n_stokes_(n_stokes), n_sky_(n_sky_pixels), dense_mode_(storage == WeightStorage::dense) {
  if (n_stokes != 1 && n_stokes != 3) throw std::invalid_argument("Pointing: n_stokes must be 1 or 3");
  if (n_sky_pixels < 0 || n_sky_pixels > std::numeric_limits<int32_t>::max())
    throw std::invalid_argument("Pointing: " + std::to_string(n_sky_pixels) + " sky pixels do not fit int32");
  sky_.reserve(expected_samples);
  if (n_stokes == 3) {
    if (dense_mode_) dense_.reserve(2 * expected_samples);
    else index_.reserve(expected_samples);
  }
}

void PointingBuilder::add(std::span<const int64_t> sky_pixel, std::span<const double> qu_weights) {
  if (n_stokes_ == 3 && qu_weights.size() != 2 * sky_pixel.size())
    throw std::invalid_argument("Pointing: " + std::to_string(qu_weights.size()) + " Q, U weights for " +
                                std::to_string(sky_pixel.size()) + " samples");
  for (std::size_t t = 0; t < sky_pixel.size(); ++t)
    add_row(sky_pixel[t], n_stokes_ == 3 ? std::array<double, 2>{qu_weights[2 * t], qu_weights[2 * t + 1]}
                                         : std::array<double, 2>{});
}

void PointingBuilder::add_angles(std::span<const int64_t> sky_pixel, std::span<const double> psi_rad) {
  if (n_stokes_ != 3) return add(sky_pixel, {});
  if (psi_rad.size() != sky_pixel.size())
    throw std::invalid_argument("Pointing: " + std::to_string(psi_rad.size()) + " angles for " +
                                std::to_string(sky_pixel.size()) + " samples");
  for (std::size_t t = 0; t < sky_pixel.size(); ++t) {
    uint64_t angle;
    std::memcpy(&angle, &psi_rad[t], sizeof angle);
    if (!have_angle_ || angle != last_angle_) {
      last_weight_ = Pointing::polariser_weight(psi_rad[t]);
      last_angle_ = angle;
      have_angle_ = true;
    }
    add_row(sky_pixel[t], last_weight_);
  }
}

void PointingBuilder::add_row(int64_t s, const std::array<double, 2>& w) {
  if ((s < 0 && s != kFlaggedPixel) || s >= n_sky_)
    throw std::invalid_argument("Pointing: sample " + std::to_string(sky_.size()) + " has pixel " +
                                std::to_string(s) + " outside [0, " + std::to_string(n_sky_) + ")");
  sky_.push_back(static_cast<int32_t>(s));
  if (n_stokes_ != 3) return;
  if (!dense_mode_) {
    if (const std::optional<uint8_t> k = pairs_.index_of(w)) {
      index_.push_back(*k);
      return;
    }
    // One pair too many for the table: every sample so far goes dense.
    const std::vector<double> table = pairs_.values();
    dense_.reserve(2 * index_.capacity());
    for (const uint8_t k : index_) dense_.insert(dense_.end(), {table[2 * k], table[2 * k + 1]});
    std::vector<uint8_t>().swap(index_);
    dense_mode_ = true;
  }
  dense_.insert(dense_.end(), {w[0], w[1]});
}

Pointing PointingBuilder::finish() {
  Pointing p;
  p.n_stokes_ = n_stokes_;
  // Dense map sky pixel → local index: O(n_samples + n_sky_pixels), no sort
  // of the samples; the local indices replace the sky indices in place.
  std::vector<int32_t> local(static_cast<std::size_t>(n_sky_), -1);
  for (const int32_t s : sky_)
    if (s >= 0) local[static_cast<std::size_t>(s)] = 0;
  int32_t next = 0;
  for (std::size_t s = 0; s < local.size(); ++s) {
    if (local[s] < 0) continue;
    local[s] = next++;
    p.sky_pixels_.push_back(static_cast<int64_t>(s));
  }
  for (int32_t& s : sky_)
    if (s >= 0) s = local[static_cast<std::size_t>(s)];  // a flagged sample stays −1: a zero row
  std::vector<int32_t>().swap(local);
  p.pixel_ = std::move(sky_);
  if (n_stokes_ == 3) {
    // No samples (a process without data): an empty table means dense, as from_weights({}, {}).
    if (!dense_mode_ && !p.pixel_.empty()) {
      p.table_ = pairs_.values();
      p.pair_ = std::move(index_);
    } else {
      p.weights_ = std::move(dense_);
    }
  }
  sky_.clear();
  p.index_runs();
  return p;
}

}  // namespace mm
