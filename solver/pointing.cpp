#include "solver/pointing.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "solver/check.hpp"
#include "solver/pointing_builder.hpp"
#include "solver/pointing_kernels.hpp"
#include "solver/weight_pairs.hpp"

namespace mm {

namespace {

// The two ways of reading sample t's (cos 2ψ, sin 2ψ); the kernels below are
// written once over either.
struct DenseWeights {
  const double* w;
  double c(std::size_t t) const { return w[2 * t]; }
  double s(std::size_t t) const { return w[2 * t + 1]; }
};
struct TableWeights {
  const uint8_t* pair;
  const double* table;
  double c(std::size_t t) const { return table[2 * std::size_t{pair[t]}]; }
  double s(std::size_t t) const { return table[2 * std::size_t{pair[t]} + 1]; }
};

// IQU: run by run of equal pixel index, as point_add: the map values are
// loaded once per run and the inner loop is a plain streaming multiply-add.
template <class Weights>
void depoint_iqu(const int32_t* pix, const double* m, Weights w, std::size_t begin, std::size_t end, double* out) {
  std::size_t t = begin;
  while (t < end) {
    const int32_t p = pix[t];
    double m0 = 0.0, m1 = 0.0, m2 = 0.0;
    if (p >= 0) {
      const double* mp = m + 3 * static_cast<std::ptrdiff_t>(p);
      m0 = mp[0];
      m1 = mp[1];
      m2 = mp[2];
    }
    for (; t < end && pix[t] == p; ++t) out[t - begin] = m0 + w.c(t) * m1 + w.s(t) * m2;
  }
}

// Consecutive samples often see the same pixel (tens of samples per pixel
// crossing): sum each run in registers and touch the map once per run. A
// read-modify-write per sample would chain every sample of a run through
// store-to-load forwarding.
template <class Weights>
void point_add_iqu(const int32_t* pix, const double* tod, Weights w, std::size_t begin, std::size_t end, double* m) {
  std::size_t t = begin;
  while (t < end) {
    const int32_t p = pix[t];
    double a0 = 0.0, a1 = 0.0, a2 = 0.0;
    for (; t < end && pix[t] == p; ++t) {
      const double y = tod[t - begin];
      a0 += y;
      a1 += w.c(t) * y;
      a2 += w.s(t) * y;
    }
    if (p < 0) continue;
    double* mp = m + 3 * static_cast<std::ptrdiff_t>(p);
    mp[0] += a0;
    mp[1] += a1;
    mp[2] += a2;
  }
}

}  // namespace

Pointing Pointing::build(std::span<const int64_t> sky_pixel, std::span<const double> psi_rad, int n_stokes,
                         int64_t n_sky_pixels, WeightStorage storage) {
  if (n_stokes == 3 && psi_rad.size() != sky_pixel.size())
    throw std::invalid_argument("Pointing: " + std::to_string(psi_rad.size()) + " angles for " +
                                std::to_string(sky_pixel.size()) + " samples");
  if (n_stokes == 3 && storage == WeightStorage::automatic) {
    // Few distinct pairs (every simulated schedule): tabled from the angles
    // directly, so the dense weights (16 B a sample, more than the whole
    // solve's pointing) are never held. The same table and indices as
    // from_weights makes of polariser_weights(psi_rad).
    WeightPairs pairs(kMaxWeightPairs);
    std::vector<uint8_t> index(psi_rad.size());
    bool fits = !psi_rad.empty();
    uint64_t last_angle = 0;
    for (std::size_t t = 0; t < psi_rad.size() && fits; ++t) {
      uint64_t angle;
      std::memcpy(&angle, &psi_rad[t], sizeof angle);
      if (t > 0 && angle == last_angle) {  // the weights of the same angle: the same pair
        index[t] = index[t - 1];
        continue;
      }
      last_angle = angle;
      const std::optional<uint8_t> k = pairs.index_of(Pointing::polariser_weight(psi_rad[t]));
      fits = k.has_value();
      if (fits) index[t] = *k;
    }
    if (fits) {
      Pointing p = from_weights(sky_pixel, {}, 1, n_sky_pixels);  // the pixel indices
      p.n_stokes_ = 3;
      p.table_ = pairs.values();
      p.pair_ = std::move(index);
      p.index_runs();
      return p;
    }
  }
  return from_weights(sky_pixel, n_stokes == 3 ? polariser_weights(psi_rad) : std::vector<double>{}, n_stokes,
                      n_sky_pixels, storage);
}

std::vector<double> Pointing::polariser_weights(std::span<const double> psi_rad) {
  std::vector<double> w(2 * psi_rad.size());
  for (std::size_t t = 0; t < psi_rad.size(); ++t) {
    const auto [c, s] = Pointing::polariser_weight(psi_rad[t]);
    w[2 * t] = c;
    w[2 * t + 1] = s;
  }
  return w;
}

Pointing Pointing::from_weights(std::span<const int64_t> sky_pixel, std::vector<double> qu_weights, int n_stokes,
                                int64_t n_sky_pixels, WeightStorage storage) {
  if (n_stokes != 1 && n_stokes != 3) throw std::invalid_argument("Pointing: n_stokes must be 1 or 3");
  if (n_stokes == 3 && qu_weights.size() != 2 * sky_pixel.size())
    throw std::invalid_argument("Pointing: " + std::to_string(qu_weights.size()) + " Q, U weights for " +
                                std::to_string(sky_pixel.size()) + " samples");
  // Whether the pairs fit a table, found before anything is built: held dense,
  // the weights are moved in as given, never copied.
  bool tabled = n_stokes == 3 && storage == WeightStorage::automatic && !sky_pixel.empty();
  WeightPairs pairs(kMaxWeightPairs);
  for (std::size_t t = 0; tabled && t < sky_pixel.size(); ++t)
    tabled = pairs.index_of({qu_weights[2 * t], qu_weights[2 * t + 1]}).has_value();
  if (tabled) {
    PointingBuilder b(3, n_sky_pixels, WeightStorage::automatic, sky_pixel.size());
    b.add(sky_pixel, qu_weights);
    std::vector<double>().swap(qu_weights);  // before the renumbering's map of the sky is made
    return b.finish();
  }
  PointingBuilder b(1, n_sky_pixels, WeightStorage::automatic, sky_pixel.size());
  b.add(sky_pixel, {});
  Pointing p = b.finish();
  p.n_stokes_ = n_stokes;
  if (n_stokes == 3) p.weights_ = std::move(qu_weights);
  return p;
}

Pointing Pointing::with_dense_weights() const {
  Pointing p = *this;
  if (!weights_in_table()) return p;
  p.weights_.resize(2 * n_samples());
  for (std::size_t t = 0; t < n_samples(); ++t) {
    const auto [c, s] = qu_weight(t);
    p.weights_[2 * t] = c;
    p.weights_[2 * t + 1] = s;
  }
  std::vector<double>().swap(p.table_);
  std::vector<uint8_t>().swap(p.pair_);
  p.runs_ = {};
  return p;
}

Pointing Pointing::without_runs() const {
  Pointing p = *this;
  p.runs_ = {};
  return p;
}

void Pointing::index_runs() {
  runs_ = n_stokes_ == 3 && weights_in_table() ? PixelRuns::of(pixel_) : PixelRuns{};
}

double Pointing::bytes_per_sample() const {
  const double n = std::max<double>(1.0, static_cast<double>(n_samples()));
  return static_cast<double>(sizeof(int32_t) * pixel_.size() + sizeof(double) * weights_.size() + pair_.size() +
                             runs_.bytes()) /
         n;
}

void Pointing::depoint(std::span<const double> map, std::size_t begin, std::size_t end, double* out) const {
  const int32_t* pix = pixel_.data();
  const double* m = map.data();
  if (n_stokes_ == 1) {  // a plain gather is faster than runs here (mapmaker-bench)
    for (std::size_t t = begin; t < end; ++t) {
      const int32_t p = pix[t];
      out[t - begin] = p >= 0 ? m[p] : 0.0;
    }
    return;
  }
  if (walks_runs())
    depoint_runs({&runs_, pair_.data(), table_.data(), weight_pairs()}, m, begin, end, out);
  else if (weights_in_table())
    depoint_iqu(pix, m, TableWeights{pair_.data(), table_.data()}, begin, end, out);
  else
    depoint_iqu(pix, m, DenseWeights{weights_.data()}, begin, end, out);
}

void Pointing::point_add(const double* tod, std::size_t begin, std::size_t end, std::span<double> map) const {
  const int32_t* pix = pixel_.data();
  double* m = map.data();
  if (n_stokes_ == 1) {  // runs of equal pixel summed in a register, as for IQU
    std::size_t t = begin;
    while (t < end) {
      const int32_t p = pix[t];
      double a = 0.0;
      for (; t < end && pix[t] == p; ++t) a += tod[t - begin];
      if (p >= 0) m[p] += a;
    }
    return;
  }
  if (walks_runs())
    point_add_runs({&runs_, pair_.data(), table_.data(), weight_pairs()}, tod, begin, end, m);
  else if (weights_in_table())
    point_add_iqu(pix, tod, TableWeights{pair_.data(), table_.data()}, begin, end, m);
  else
    point_add_iqu(pix, tod, DenseWeights{weights_.data()}, begin, end, m);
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
  index_runs();  // neighbouring runs may now share the index −1
}

}  // namespace mm
