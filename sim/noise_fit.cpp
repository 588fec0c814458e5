#include "sim/noise_fit.hpp"

#include <fftw3.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace mm::sim {

namespace {

// The periodogram of the first differences y_t = x_t − x_{t−1}, tapered
// at both ends, at the frequencies f_k = k / (m t_samp), 0 < f_k <
// min(f_max, Nyquist), each with the factor 4 sin²(π f t_samp) that the
// differencing puts on P(f). Why: a red spectrum's periodogram leaks from its
// low frequencies into the high ones (an interval's two ends do not meet);
// the differences make α = 2 flat at low f. They make the white part blue,
// which leaks the other way through the window's sidelobes (α = 1.3 came out
// 0.66 of its error high, with errors 1.6 times too small, on 40 realisations);
// a cosine taper over 5 % at each end takes that leak too (mean pulls within
// 0.3, their rms 0.84–1.07, for α = 2 and 1.3), and costs about 5 % in variance.
struct Periodogram {
  std::vector<double> f, power, filter;
};

constexpr double kTaperShare = 0.05;  // of the samples, at each end

Periodogram difference_periodogram(std::span<const double> x, double rate, double fmax) {
  const std::size_t m = x.size() - 1;
  double* y = fftw_alloc_real(m);
  fftw_complex* spec = fftw_alloc_complex(m / 2 + 1);
  if (!y || !spec) throw std::bad_alloc();
  const double edge = kTaperShare * static_cast<double>(m);
  double w2 = 0;  // Σ w², for the taper's loss of power
  for (std::size_t t = 0; t < m; ++t) {
    const double from_end = static_cast<double>(std::min(t, m - 1 - t));
    const double w = from_end < edge ? 0.5 * (1 - std::cos(std::numbers::pi * from_end / edge)) : 1.0;
    w2 += w * w;
    y[t] = w * (x[t + 1] - x[t]);
  }
  const double power_norm = static_cast<double>(m) / w2;
  fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(m), y, spec, FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  Periodogram p;
  const double t_samp = 1.0 / rate;
  for (std::size_t k = 1; 2 * k < m; ++k) {  // neither f = 0 nor Nyquist
    const double f = static_cast<double>(k) * rate / static_cast<double>(m);
    if (fmax > 0 && f > fmax) break;
    const double s = std::sin(std::numbers::pi * f * t_samp);
    p.f.push_back(f);
    p.power.push_back((spec[k][0] * spec[k][0] + spec[k][1] * spec[k][1]) * t_samp / static_cast<double>(m) *
                      power_norm);
    p.filter.push_back(4 * s * s);
  }
  fftw_free(y);
  fftw_free(spec);
  return p;
}

// θ = (log σ², log f_knee, α): the model's log Q_k = log(filter_k t_samp) + θ₀ +
// log(1 + (f_knee / f_k)^α), and its gradient in θ.
struct Model {
  double log_q;
  Eigen::Vector3d grad;
};
Model model(const Eigen::Vector3d& th, double f, double filter, double t_samp) {
  const double h = th(2) * (th(1) - std::log(f));
  const double l = h > 0 ? h + std::log1p(std::exp(-h)) : std::log1p(std::exp(h));  // log(1 + e^h)
  const double w = 1.0 / (1.0 + std::exp(-h));                                       // e^h / (1 + e^h)
  return {std::log(filter * t_samp) + th(0) + l, Eigen::Vector3d(1.0, th(2) * w, (th(1) - std::log(f)) * w)};
}

// Whittle's negative log-likelihood Σ log Q + I / Q, its gradient and the
// Fisher matrix Σ ∇log Q ∇log Qᵀ (the expected Hessian).
double whittle(const Periodogram& p, const Eigen::Vector3d& th, double t_samp, Eigen::Vector3d* grad,
               Eigen::Matrix3d* fisher) {
  double nll = 0;
  if (grad) grad->setZero();
  if (fisher) fisher->setZero();
  for (std::size_t k = 0; k < p.f.size(); ++k) {
    const Model m = model(th, p.f[k], p.filter[k], t_samp);
    const double ratio = p.power[k] * std::exp(-m.log_q);
    nll += m.log_q + ratio;
    if (grad) *grad += (1 - ratio) * m.grad;
    if (fisher) *fisher += m.grad * m.grad.transpose();
  }
  return nll;
}

}  // namespace

NoiseFit fit_noise(std::span<const double> tod, double sample_rate_hz, double fmax_hz) {
  if (!(sample_rate_hz > 0) || !std::isfinite(sample_rate_hz))
    throw std::invalid_argument("fit_noise: sample_rate_hz must be > 0, got " + std::to_string(sample_rate_hz));
  if (tod.size() < 64)
    throw std::invalid_argument("fit_noise: " + std::to_string(tod.size()) +
                                " samples; a noise fit needs at least 64 in an interval");
  for (std::size_t t = 0; t < tod.size(); ++t)
    if (!std::isfinite(tod[t])) throw std::invalid_argument("fit_noise: sample " + std::to_string(t) + " is not finite");
  const double t_samp = 1.0 / sample_rate_hz;
  const Periodogram p = difference_periodogram(tod, sample_rate_hz, fmax_hz);
  if (p.f.size() < 8) throw std::invalid_argument("fit_noise: fewer than 8 frequencies below fmax_hz");
  // Start: the white level from the upper half of the band, f_knee where the
  // spectrum, averaged in octaves from the top, first exceeds twice it.
  double white = 0;
  std::size_t upper = 0;
  for (std::size_t k = p.f.size() / 2; k < p.f.size(); ++k, ++upper) white += p.power[k] / (p.filter[k] * t_samp);
  white /= static_cast<double>(std::max<std::size_t>(1, upper));
  double fknee0 = p.f.front();
  for (std::size_t hi = p.f.size(); hi > 1; hi /= 2) {
    double mean = 0;
    for (std::size_t k = hi / 2; k < hi; ++k) mean += p.power[k] / (p.filter[k] * t_samp);
    mean /= static_cast<double>(hi - hi / 2);
    if (mean > 2 * white) {
      fknee0 = p.f[hi - 1];
      break;
    }
  }
  Eigen::Vector3d th(std::log(white), std::log(fknee0), 2.0);
  NoiseFit out;
  Eigen::Vector3d grad;
  Eigen::Matrix3d fisher;
  double nll = whittle(p, th, t_samp, &grad, &fisher);
  // Fisher scoring, each step halved until the likelihood improves; α kept in (0.05, 8).
  for (out.iterations = 1; out.iterations <= 100; ++out.iterations) {
    Eigen::Vector3d step = fisher.ldlt().solve(grad);
    step(1) = std::clamp(step(1), -2.0, 2.0);
    step(2) = std::clamp(step(2), -1.0, 1.0);
    double next = 0;
    Eigen::Vector3d trial;
    bool better = false;
    for (int halve = 0; halve < 30 && !better; ++halve, step *= 0.5) {
      trial = th - step;
      trial(2) = std::clamp(trial(2), 0.05, 8.0);
      next = whittle(p, trial, t_samp, nullptr, nullptr);
      better = next <= nll;
    }
    if (!better) break;
    const double change = (trial - th).cwiseAbs().maxCoeff();
    th = trial;
    nll = whittle(p, th, t_samp, &grad, &fisher);
    if (change < 1e-9) {
      out.converged = true;
      break;
    }
  }
  const Eigen::Matrix3d cov = fisher.inverse();
  out.params.sigma2_k2 = std::exp(th(0));
  out.params.fknee_hz = std::exp(th(1));
  out.params.alpha = th(2);
  out.params.sample_rate_hz = sample_rate_hz;
  out.sigma2_error = out.params.sigma2_k2 * std::sqrt(cov(0, 0));
  out.fknee_error = out.params.fknee_hz * std::sqrt(cov(1, 1));
  out.alpha_error = std::sqrt(cov(2, 2));
  out.frequencies = p.f.size();
  return out;
}

NoiseFit fit_noise_with_gaps(std::span<const double> tod, std::span<const char> gap, double sample_rate_hz,
                             double fmax_hz, std::size_t* filled) {
  if (gap.size() != tod.size())
    throw std::invalid_argument("fit_noise_with_gaps: " + std::to_string(gap.size()) + " gap flags for " +
                                std::to_string(tod.size()) + " samples");
  if (std::all_of(gap.begin(), gap.end(), [](char g) { return g == 0; })) {  // nothing to fill: no copy
    if (filled) *filled = 0;
    return fit_noise(tod, sample_rate_hz, fmax_hz);
  }
  std::vector<double> r(tod.begin(), tod.end());
  const std::size_t n = r.size();
  std::size_t gaps = 0;
  for (std::size_t t = 0; t < n;) {
    if (!gap[t]) {
      ++t;
      continue;
    }
    const std::size_t b = t;
    while (t < n && gap[t]) ++t;
    if (b == 0 && t == n) throw std::invalid_argument("every sample is flagged or unpredicted: nothing to fit");
    const double lo = b > 0 ? r[b - 1] : r[t], hi = t < n ? r[t] : r[b - 1];
    for (std::size_t k = b; k < t; ++k)
      r[k] = lo + static_cast<double>(k - b + 1) / static_cast<double>(t - b + 1) * (hi - lo);
    gaps += t - b;
  }
  NoiseFit fit = fit_noise(r, sample_rate_hz, fmax_hz);
  const double kept = 1.0 - static_cast<double>(gaps) / static_cast<double>(n);
  fit.params.sigma2_k2 /= kept;
  fit.sigma2_error /= kept;
  const double knee_scale = std::pow(kept, 1.0 / fit.params.alpha);
  fit.params.fknee_hz *= knee_scale;
  fit.fknee_error *= knee_scale;
  if (filled) *filled = gaps;
  return fit;
}

}  // namespace mm::sim
