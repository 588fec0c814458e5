#include "solver/block_diagonal.hpp"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace mm {

namespace {
Eigen::Matrix3d unpack(const double* v) {
  Eigen::Matrix3d m;
  m << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  return m;
}
}  // namespace

PixelBlocks PixelBlocks::accumulate(const Pointing& pointing, const InverseNoise& noise) {
  PixelBlocks b;
  b.n_stokes = pointing.n_stokes();
  const std::size_t np = pointing.n_pixels();
  b.hits.assign(np, 0.0);
  b.values.assign(np * (b.n_stokes == 3 ? 6 : 1), 0.0);
  const auto pix = pointing.pixel_index();
  for (std::size_t j = 0; j < noise.n_intervals(); ++j) {
    const double c0 = noise.diagonal(j);
    for (std::size_t t = noise.interval_begin(j); t < noise.interval_end(j); ++t) {
      const int32_t p = pix[t];
      if (p < 0) continue;
      const auto up = static_cast<std::size_t>(p);
      b.hits[up] += 1.0;
      if (b.n_stokes == 1) {
        b.values[up] += c0;
        continue;
      }
      const auto [c, s] = pointing.qu_weight(t);
      double* v = &b.values[6 * up];
      v[0] += c0;
      v[1] += c0 * c;
      v[2] += c0 * s;
      v[3] += c0 * c * c;
      v[4] += c0 * c * s;
      v[5] += c0 * s * s;
    }
  }
  return b;
}

double PixelBlocks::rcond(std::size_t p) const {
  if (n_stokes == 1) return values[p] > 0 ? 1.0 : 0.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(unpack(&values[6 * p]), Eigen::EigenvaluesOnly);
  const auto ev = eig.eigenvalues();
  return ev(2) > 0 ? std::max(0.0, ev(0)) / ev(2) : 0.0;
}

std::vector<char> ill_conditioned_pixels(const PixelBlocks& blocks, double rcond_threshold) {
  std::vector<char> drop(blocks.n_pixels(), 0);
  for (std::size_t p = 0; p < drop.size(); ++p)
    drop[p] = blocks.hits[p] == 0 || blocks.rcond(p) < rcond_threshold;
  return drop;
}

BlockDiagonal BlockDiagonal::from(const PixelBlocks& blocks) {
  BlockDiagonal m;
  m.n_stokes_ = blocks.n_stokes;
  m.inverse_.assign(blocks.values.size(), 0.0);
  for (std::size_t p = 0; p < blocks.n_pixels(); ++p) {
    if (m.n_stokes_ == 1) {
      if (!(blocks.values[p] > 0)) throw std::invalid_argument("BlockDiagonal: pixel " + std::to_string(p) + " is singular");
      m.inverse_[p] = 1.0 / blocks.values[p];
      continue;
    }
    const Eigen::Matrix3d a = unpack(&blocks.values[6 * p]);
    Eigen::LLT<Eigen::Matrix3d> llt(a);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("BlockDiagonal: pixel " + std::to_string(p) + " has a singular block");
    const Eigen::Matrix3d inv = llt.solve(Eigen::Matrix3d::Identity());
    double* v = &m.inverse_[6 * p];
    v[0] = inv(0, 0);
    v[1] = inv(0, 1);
    v[2] = inv(0, 2);
    v[3] = inv(1, 1);
    v[4] = inv(1, 2);
    v[5] = inv(2, 2);
  }
  return m;
}

void BlockDiagonal::apply_impl(std::span<const double> r, std::span<double> z) const {
  if (n_stokes_ == 1) {
    for (std::size_t p = 0; p < inverse_.size(); ++p) z[p] = inverse_[p] * r[p];
    return;
  }
  const std::size_t np = inverse_.size() / 6;
  for (std::size_t p = 0; p < np; ++p) {
    const double* v = &inverse_[6 * p];
    const double* x = &r[3 * p];
    double* y = &z[3 * p];
    y[0] = v[0] * x[0] + v[1] * x[1] + v[2] * x[2];
    y[1] = v[1] * x[0] + v[3] * x[1] + v[4] * x[2];
    y[2] = v[2] * x[0] + v[4] * x[1] + v[5] * x[2];
  }
}

void BlockDiagonal::apply_blocks(std::span<const double> x, std::span<double> y, std::size_t first_pixel) const {
  if (n_stokes_ == 1) {
    for (std::size_t p = 0; p < x.size(); ++p) y[p] = x[p] / inverse_[first_pixel + p];
    return;
  }
  for (std::size_t p = 0; p < x.size() / 3; ++p) {
    const Eigen::Matrix3d block = unpack(&inverse_[6 * (first_pixel + p)]).inverse();  // SPD 3 × 3
    Eigen::Map<Eigen::Vector3d> out(&y[3 * p]);
    out = block * Eigen::Map<const Eigen::Vector3d>(&x[3 * p]);
  }
}

}  // namespace mm
