#include "solver/pointing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "solver/check.hpp"

namespace mm {

Pointing Pointing::build(std::span<const int64_t> sky_pixel, std::span<const double> psi_rad, int n_stokes,
                         int64_t n_sky_pixels) {
  if (n_stokes == 3 && psi_rad.size() != sky_pixel.size())
    throw std::invalid_argument("Pointing: " + std::to_string(psi_rad.size()) + " angles for " +
                                std::to_string(sky_pixel.size()) + " samples");
  return from_weights(sky_pixel, n_stokes == 3 ? polariser_weights(psi_rad) : std::vector<double>{}, n_stokes,
                      n_sky_pixels);
}

std::vector<double> Pointing::polariser_weights(std::span<const double> psi_rad) {
  std::vector<double> w(2 * psi_rad.size());
  for (std::size_t t = 0; t < psi_rad.size(); ++t) {
    w[2 * t] = std::cos(2.0 * psi_rad[t]);
    w[2 * t + 1] = std::sin(2.0 * psi_rad[t]);
  }
  return w;
}

Pointing Pointing::from_weights(std::span<const int64_t> sky_pixel, std::vector<double> qu_weights, int n_stokes,
                                int64_t n_sky_pixels) {
  if (n_stokes != 1 && n_stokes != 3) throw std::invalid_argument("Pointing: n_stokes must be 1 or 3");
  if (n_stokes == 3 && qu_weights.size() != 2 * sky_pixel.size())
    throw std::invalid_argument("Pointing: " + std::to_string(qu_weights.size()) + " Q, U weights for " +
                                std::to_string(sky_pixel.size()) + " samples");
  Pointing p;
  p.n_stokes_ = n_stokes;

  // Dense map sky pixel → local index: O(n_samples + n_sky_pixels), no sort of the TOD.
  std::vector<int32_t> local(static_cast<std::size_t>(n_sky_pixels), -1);
  for (std::size_t t = 0; t < sky_pixel.size(); ++t) {
    const int64_t s = sky_pixel[t];
    if (s < 0 || s >= n_sky_pixels)
      throw std::invalid_argument("Pointing: sample " + std::to_string(t) + " has pixel " + std::to_string(s) +
                                  " outside [0, " + std::to_string(n_sky_pixels) + ")");
    local[static_cast<std::size_t>(s)] = 0;
  }
  int32_t next = 0;
  for (std::size_t s = 0; s < local.size(); ++s) {
    if (local[s] < 0) continue;
    MM_ASSERT(next < std::numeric_limits<int32_t>::max(), "more observed pixels than int32 holds");
    local[s] = next++;
    p.sky_pixels_.push_back(static_cast<int64_t>(s));
  }
  p.pixel_.resize(sky_pixel.size());
  for (std::size_t t = 0; t < sky_pixel.size(); ++t) p.pixel_[t] = local[static_cast<std::size_t>(sky_pixel[t])];
  if (n_stokes == 3) p.weights_ = std::move(qu_weights);
  return p;
}

void Pointing::depoint(std::span<const double> map, std::size_t begin, std::size_t end, double* out) const {
  // IQU: run by run of equal pixel index, as point_add: the map values are
  // loaded once per run and the inner loop is a plain streaming multiply-add.
  const int32_t* pix = pixel_.data();
  const double* m = map.data();
  if (n_stokes_ == 1) {  // a plain gather is faster than runs here (mapmaker-bench)
    for (std::size_t t = begin; t < end; ++t) {
      const int32_t p = pix[t];
      out[t - begin] = p >= 0 ? m[p] : 0.0;
    }
    return;
  }
  std::size_t t = begin;
  const double* w = weights_.data();
  while (t < end) {
    const int32_t p = pix[t];
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    if (p >= 0) {
      const double* mp = m + 3 * static_cast<std::ptrdiff_t>(p);
      m0 = mp[0];
      m1 = mp[1];
      m2 = mp[2];
    }
    for (; t < end && pix[t] == p; ++t) out[t - begin] = m0 + w[2 * t] * m1 + w[2 * t + 1] * m2;
  }
}

void Pointing::point_add(const double* tod, std::size_t begin, std::size_t end, std::span<double> map) const {
  // Consecutive samples often see the same pixel (tens of samples per pixel
  // crossing): sum each run in registers and touch the map once per run. A
  // read-modify-write per sample would chain every sample of a run through
  // store-to-load forwarding.
  const int32_t* pix = pixel_.data();
  double* m = map.data();
  if (n_stokes_ == 1) {
    std::size_t t = begin;
    while (t < end) {
      const int32_t p = pix[t];
      double a = 0.0;
      for (; t < end && pix[t] == p; ++t) a += tod[t - begin];
      if (p >= 0) m[p] += a;
    }
    return;
  }
  const double* w = weights_.data();
  std::size_t t = begin;
  while (t < end) {
    const int32_t p = pix[t];
    double a0 = 0.0, a1 = 0.0, a2 = 0.0;
    for (; t < end && pix[t] == p; ++t) {
      const double y = tod[t - begin];
      a0 += y;
      a1 += w[2 * t] * y;
      a2 += w[2 * t + 1] * y;
    }
    if (p < 0) continue;
    double* mp = m + 3 * static_cast<std::ptrdiff_t>(p);
    mp[0] += a0;
    mp[1] += a1;
    mp[2] += a2;
  }
}

void Pointing::apply_impl(std::span<const double> map, std::span<double> tod) const {
  depoint(map, 0, n_samples(), tod.data());
}

void Pointing::apply_transpose_impl(std::span<const double> tod, std::span<double> map) const {
  std::fill(map.begin(), map.end(), 0.0);
  point_add(tod.data(), 0, n_samples(), map);
}

void Pointing::remove_pixels(std::span<const char> drop) {
  MM_ASSERT(drop.size() == sky_pixels_.size(), "one flag per pixel");
  std::vector<int32_t> renumber(drop.size(), -1);
  std::vector<int64_t> kept;
  for (std::size_t p = 0; p < drop.size(); ++p) {
    if (drop[p]) continue;
    renumber[p] = static_cast<int32_t>(kept.size());
    kept.push_back(sky_pixels_[p]);
  }
  for (auto& p : pixel_)
    if (p >= 0) p = renumber[static_cast<std::size_t>(p)];
  sky_pixels_ = std::move(kept);
}

}  // namespace mm
