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
  marginal_ = MarginalSamples(pointing, noise);
  for (std::size_t k = 0; k < marginal_.n_slots(); ++k)
    flagged_values_.emplace_back(marginal_.offsets(static_cast<int>(k)).size());
}

template <class Gather>
void SystemMatrix::weighted_transpose(Gather&& gather, std::span<double> y, std::span<const char> active) const {
  std::fill(y.begin(), y.end(), 0.0);
  for (auto& p : partial_) std::fill(p.begin(), p.end(), 0.0);
  const bool marginal = !marginal_.empty();
  // Pᵀ N⁻¹ s, recording (N⁻¹ s)_f at the flagged samples f.
  accumulate(gather, y, active, marginal);
  if (marginal) {
    // ẑ = K⁻¹ (N⁻¹ s)_f on each interval with flagged samples, then
    // −Pᵀ N⁻¹ ẑ (marginal_samples.hpp): the Schur complement's term.
    const auto slots = static_cast<int>(marginal_.n_slots());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) if (threads_ > 1)
    for (int k = 0; k < slots; ++k)
      if (active.empty() || active[marginal_.interval(k)]) marginal_.solve(k, flagged_values_[static_cast<std::size_t>(k)]);
    // Few flagged samples (an isolated glitch, the samples of a few excluded
    // pixels): N⁻¹ ẑ summed directly around each, n_f (2λ + 1) terms, where a
    // second band product would cost the whole interval again (3 flagged
    // samples doubled a 128,000-sample grid's time per iteration).
    std::vector<char> flagged_active(noise_->n_intervals(), 0);
    std::vector<int> direct;
    for (int k = 0; k < slots; ++k) {
      const std::size_t j = marginal_.interval(k);
      if (!active.empty() && !active[j]) continue;
      const double terms = static_cast<double>(marginal_.offsets(k).size()) *
                           static_cast<double>(2 * noise_->block(j).lambda() + 1);
      if (terms <= kDirectTermsPerSample * static_cast<double>(noise_->interval_end(j) - noise_->interval_begin(j)))
        direct.push_back(k);
      else
        flagged_active[j] = 1;
    }
    if (!direct.empty()) subtract_direct(direct, y);
    if (std::find(flagged_active.begin(), flagged_active.end(), 1) != flagged_active.end())
      accumulate(
          [&](std::size_t j, std::size_t i0, std::size_t i1, double* dst) {
            std::fill(dst, dst + (i1 - i0), 0.0);
            const int k = marginal_.slot_of(j);
            const std::span<const std::size_t> off = marginal_.offsets(k);
            const std::vector<double>& z = flagged_values_[static_cast<std::size_t>(k)];
            for (auto at = std::lower_bound(off.begin(), off.end(), i0); at != off.end() && *at < i1; ++at)
              dst[*at - i0] = -z[static_cast<std::size_t>(at - off.begin())];
          },
          y, flagged_active, false);
  }
  // Sum the threads' partial maps in a fixed order; with the static schedule the
  // result is the same on every run with the same thread count.
  for (const auto& p : partial_)
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += p[i];
  const double t0 = timing_ ? now_s() : 0;
  domain_->reduce(y);
  if (timing_) {
    timings_.reduce_s += now_s() - t0;
    ++timings_.products;
  }
}

void SystemMatrix::subtract_direct(const std::vector<int>& slots, std::span<double> y) const {
  const auto count = static_cast<int>(slots.size());
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    std::span<double> acc = tid == 0 ? y : std::span<double>(partial_[tid - 1]);
    std::vector<double> c;
    // Static: the same slot on the same thread every product, so the partial
    // maps add in a fixed order (the result does not depend on the run).
#pragma omp for schedule(static, 1)
    for (int i = 0; i < count; ++i) {
      const int k = slots[static_cast<std::size_t>(i)];
      const std::size_t j = marginal_.interval(k), begin = noise_->interval_begin(j);
      const std::size_t n = noise_->interval_end(j) - begin;
      const std::span<const double> row = noise_->block(j).row();
      const std::size_t lambda = row.size() - 1;
      const std::span<const std::size_t> off = marginal_.offsets(k);
      const std::vector<double>& z = flagged_values_[static_cast<std::size_t>(k)];
      // Windows [f − λ, f + λ] of consecutive flagged samples merged into runs.
      for (std::size_t a = 0; a < off.size();) {
        const std::size_t r0 = off[a] > lambda ? off[a] - lambda : 0;
        std::size_t last = a;
        while (last + 1 < off.size() && off[last + 1] <= off[last] + 2 * lambda + 1) ++last;
        const std::size_t r1 = std::min(n, off[last] + lambda + 1);
        c.assign(r1 - r0, 0.0);
        for (std::size_t f = a; f <= last; ++f) {
          const std::size_t t0 = off[f] > lambda ? off[f] - lambda : 0, t1 = std::min(n, off[f] + lambda + 1);
          for (std::size_t t = t0; t < t1; ++t) c[t - r0] -= z[f] * row[t > off[f] ? t - off[f] : off[f] - t];
        }
        pointing_->point_add(c.data(), begin + r0, begin + r1, acc);
        a = last + 1;
      }
    }
  }
}

template <class Gather>
void SystemMatrix::accumulate(Gather&& gather, std::span<double> y, std::span<const char> active,
                              bool record_flagged) const {
  const bool timing = timing_;
  double t_gather = 0, t_fft = 0, t_scatter = 0;
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    std::span<double> acc = tid == 0 ? y : std::span<double>(partial_[tid - 1]);
    const FftBuffer& buffer = buffers_[tid];
    double mark = 0, tg = 0, tf = 0, ts = 0;
#pragma omp for schedule(static, 1)
    for (std::size_t w = 0; w < items_.size(); ++w) {
      const auto [j, k] = items_[w];
      if (!active.empty() && !active[j]) continue;
      const std::size_t offset = noise_->interval_begin(j);
      const int slot = record_flagged ? marginal_.slot_of(j) : -1;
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
            if (slot >= 0) {  // blocks cover disjoint samples: no two threads write one value
              const std::span<const std::size_t> off = marginal_.offsets(slot);
              std::vector<double>& w_f = flagged_values_[static_cast<std::size_t>(slot)];
              for (auto at = std::lower_bound(off.begin(), off.end(), i0); at != off.end() && *at < i1; ++at)
                w_f[static_cast<std::size_t>(at - off.begin())] = src[*at - i0];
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
  if (timing) {
    timings_.depoint_s += t_gather;
    timings_.fft_s += t_fft;
    timings_.point_s += t_scatter;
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
  const std::span<const int32_t> pixel = pointing_->pixel_index();
  weighted_transpose(
      [&](std::size_t j, std::size_t i0, std::size_t i1, double* dst) {
        const std::size_t offset = noise_->interval_begin(j);
        for (std::size_t t = offset + i0; t < offset + i1; ++t) *dst++ = pixel[t] < 0 ? 0.0 : tod[t];
      },
      b);
}

}  // namespace mm
