#pragma once
// Small random map-making problems with dense twins of every operator, for
// checking the matrix-free operators against explicit matrices.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "solver/inverse_noise.hpp"
#include "solver/pointing.hpp"

namespace mm::test {

struct TinyData {
  std::vector<int64_t> sky_pixel;  // (n_samples)
  std::vector<double> psi;         // (n_samples)
  std::vector<std::size_t> interval_begin;
  int64_t n_sky = 0;
};

// n_samples samples on n_sky sky pixels (every pixel hit, at varied angles),
// split into intervals of the given lengths. dwell = 0: a random pixel per
// sample; dwell = k: a scan that stays k samples on each pixel and sweeps
// them in order, so the 1/f noise correlates the pixels (small eigenvalues).
inline TinyData tiny_data(const std::vector<std::size_t>& lengths, int64_t n_sky, unsigned seed,
                          std::size_t dwell = 0) {
  TinyData d;
  d.n_sky = n_sky;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> pix(0, n_sky - 1);
  std::uniform_real_distribution<double> ang(0, std::numbers::pi);
  d.interval_begin = {0};
  for (auto n : lengths) d.interval_begin.push_back(d.interval_begin.back() + n);
  const std::size_t total = d.interval_begin.back();
  for (std::size_t t = 0; t < total; ++t) {
    if (dwell > 0) d.sky_pixel.push_back(static_cast<int64_t>((t / dwell) % static_cast<std::size_t>(n_sky)));
    else d.sky_pixel.push_back(t < static_cast<std::size_t>(n_sky) ? static_cast<int64_t>(t) : pix(rng));
    d.psi.push_back(ang(rng));
  }
  return d;
}

// 1/f + white PSD (K² s) at 10 Hz sampling.
inline double one_over_f_psd(double f, double fknee) {
  const double sigma2 = 1.0, t_samp = 0.1;
  if (f == 0) return fknee > 0 ? std::numeric_limits<double>::infinity() : sigma2 * t_samp;
  return sigma2 * t_samp * (1 + (fknee / f) * (fknee / f));
}

inline Eigen::MatrixXd dense_pointing(const Pointing& p) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p.rows()), static_cast<Eigen::Index>(p.cols()));
  const auto pix = p.pixel_index();
  for (std::size_t t = 0; t < p.rows(); ++t) {
    if (pix[t] < 0) continue;
    const auto r = static_cast<Eigen::Index>(t);
    if (p.n_stokes() == 1) {
      m(r, pix[t]) = 1;
    } else {
      m(r, 3 * pix[t]) = 1;
      const auto [c, s] = p.qu_weight(t);
      m(r, 3 * pix[t] + 1) = c;
      m(r, 3 * pix[t] + 2) = s;
    }
  }
  return m;
}

inline Eigen::MatrixXd dense_inverse_noise(const InverseNoise& n) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n.rows()), static_cast<Eigen::Index>(n.rows()));
  for (std::size_t j = 0; j < n.n_intervals(); ++j) {
    const auto row = n.block(j).row();
    const std::size_t b = n.interval_begin(j), e = n.interval_end(j);
    for (std::size_t r = b; r < e; ++r)
      for (std::size_t c = b; c < e; ++c) {
        const std::size_t lag = r > c ? r - c : c - r;
        if (lag < row.size()) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[lag];
      }
  }
  return m;
}

inline std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<double> v(n);
  for (auto& x : v) x = g(rng);
  return v;
}

inline Eigen::Map<const Eigen::VectorXd> as_eigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace mm::test

#include "solver/block_diagonal.hpp"
#include "solver/fft_plans.hpp"
#include "solver/pixel_domain.hpp"
#include "solver/system_matrix.hpp"

namespace mm::test {

// Every operator of a small problem, with its dense twins.
struct TinyProblem {
  TinyData data;
  SerialCommunicator comm;
  FftPlanCache plans;
  std::unique_ptr<Pointing> pointing;
  std::unique_ptr<InverseNoise> noise;
  std::unique_ptr<PixelDomain> domain;
  std::unique_ptr<SystemMatrix> a;

  TinyProblem(const std::vector<std::size_t>& lengths, int64_t n_sky, int n_stokes, std::size_t lambda,
              int threads = 1, std::size_t block = 0, unsigned seed = 11, std::size_t dwell = 0)
      : data(tiny_data(lengths, n_sky, seed, dwell)) {
    pointing = std::make_unique<Pointing>(Pointing::build(data.sky_pixel, data.psi, n_stokes, n_sky));
    std::vector<std::vector<double>> rows;
    for (std::size_t j = 0; j < lengths.size(); ++j) {
      const double fk = j % 2 ? 0.5 : 1.0;
      rows.push_back(inverse_noise_row([fk](double f) { return one_over_f_psd(f, fk); }, 10, lengths[j],
                                       {lambda, false}));
    }
    noise = std::make_unique<InverseNoise>(data.interval_begin, std::move(rows), plans, block);
    domain = std::make_unique<PixelDomain>(pointing->sky_pixels(), n_stokes, comm);
    a = std::make_unique<SystemMatrix>(*pointing, *noise, *domain, threads);
  }

  Eigen::MatrixXd dense_a() const {
    const Eigen::MatrixXd p = dense_pointing(*pointing);
    return p.transpose() * dense_inverse_noise(*noise) * p;
  }
};

}  // namespace mm::test
