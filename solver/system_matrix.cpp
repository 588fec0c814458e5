#include "solver/system_matrix.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "solver/clock.hpp"

namespace mm {

SystemMatrix::SystemMatrix(const Pointing& pointing, const InverseNoise& noise, const PixelDomain& domain,
                           int threads)
    : pointing_(&pointing), noise_(&noise), domain_(&domain), threads_(std::max(1, threads)) {
  if (pointing.n_samples() != noise.rows())
    throw std::invalid_argument("SystemMatrix: pointing has " + std::to_string(pointing.n_samples()) +
                                " samples, noise " + std::to_string(noise.rows()));
  if (pointing.cols() != domain.size())
    throw std::invalid_argument("SystemMatrix: pointing has " + std::to_string(pointing.cols()) +
                                " columns, pixel domain " + std::to_string(domain.size()));
  for (std::size_t j = 0; j < noise.n_intervals(); ++j)
    for (std::size_t k = 0; k < noise.block(j).n_blocks(); ++k) items_.push_back({j, k});
  for (int t = 0; t < threads_; ++t) buffers_.emplace_back(noise.max_block_length());
  partial_.resize(static_cast<std::size_t>(threads_ - 1), std::vector<double>(domain.size()));
}

template <class Gather>
void SystemMatrix::weighted_transpose(Gather&& gather, std::span<double> y, std::span<const char> active) const {
  std::fill(y.begin(), y.end(), 0.0);
  const bool timing = timing_;
  double t_gather = 0, t_fft = 0, t_scatter = 0;
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    std::span<double> acc = tid == 0 ? y : std::span<double>(partial_[tid - 1]);
    if (tid > 0) std::fill(acc.begin(), acc.end(), 0.0);
    const FftBuffer& buffer = buffers_[tid];
    double mark = 0, tg = 0, tf = 0, ts = 0;
#pragma omp for schedule(static, 1)
    for (std::size_t w = 0; w < items_.size(); ++w) {
      const auto [j, k] = items_[w];
      if (!active.empty() && !active[j]) continue;
      const std::size_t offset = noise_->interval_begin(j);
      if (timing) mark = now_s();
      noise_->block(j).apply_block(
          k, buffer,
          [&](std::size_t i0, std::size_t i1, double* dst) {
            gather(j, i0, i1, dst);
            if (timing) {
              const double t = now_s();
              tg += t - mark;
              mark = t;
            }
          },
          [&](std::size_t i0, std::size_t i1, const double* src) {
            if (timing) {
              const double t = now_s();
              tf += t - mark;
              mark = t;
            }
            pointing_->point_add(src, offset + i0, offset + i1, acc);
            if (timing) ts += now_s() - mark;
          });
    }
    if (tid == 0) {
      t_gather = tg;
      t_fft = tf;
      t_scatter = ts;
    }
  }
  // Sum the threads' partial maps in a fixed order; with the static schedule the
  // result is the same on every run with the same thread count.
  for (const auto& p : partial_)
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += p[i];
  const double t0 = timing ? now_s() : 0;
  domain_->reduce(y);
  if (timing) {
    timings_.depoint_s += t_gather;
    timings_.fft_s += t_fft;
    timings_.point_s += t_scatter;
    timings_.reduce_s += now_s() - t0;
    ++timings_.products;
  }
}

void SystemMatrix::product(std::span<const double> x, std::span<double> y, std::span<const char> active) const {
  weighted_transpose(
      [&](std::size_t j, std::size_t i0, std::size_t i1, double* dst) {
        const std::size_t offset = noise_->interval_begin(j);
        pointing_->depoint(x, offset + i0, offset + i1, dst);
      },
      y, active);
}

void SystemMatrix::apply_impl(std::span<const double> x, std::span<double> y) const { product(x, y, {}); }

void SystemMatrix::apply_on_intervals(std::span<const double> x, std::span<double> y,
                                      std::span<const char> active) const {
  if (x.size() != cols() || y.size() != rows() || active.size() != noise_->n_intervals())
    throw std::invalid_argument("SystemMatrix::apply_on_intervals: sizes do not match the problem");
  product(x, y, active);
}

void SystemMatrix::rhs(std::span<const double> tod, std::span<double> b) const {
  if (tod.size() != pointing_->n_samples() || b.size() != domain_->size())
    throw std::invalid_argument("SystemMatrix::rhs: sizes do not match the problem");
  weighted_transpose(
      [&](std::size_t j, std::size_t i0, std::size_t i1, double* dst) {
        const std::size_t offset = noise_->interval_begin(j);
        std::copy(tod.data() + offset + i0, tod.data() + offset + i1, dst);
      },
      b);
}

}  // namespace mm
