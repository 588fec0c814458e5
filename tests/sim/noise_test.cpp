// Noise: the simulated 1/f + white noise has the PSD it claims, and is a pure
// function of its RandomStream key; the streams themselves are uniform / normal.
#include "sim/noise.hpp"
#include "sim/observation.hpp"

#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sim/random_stream.hpp"

namespace mm::sim {
namespace {

// Hann-windowed periodogram of x, k = 0 … n/2:
//   I_k = t_samp |Σ_t w_t x_t e^{−2πi k t / n}|² / Σ_t w_t²,   w_t = (1 − cos 2πt/n) / 2,
// an estimate of P(f_k = k / (n t_samp)) with E[I_k] ≈ P(f_k) for a smooth P.
// The taper matters: the rectangular window's power sidelobes fall as 1/Δk², as
// fast as the 1/f² PSD itself, so the huge power below the first bin would leak a
// random, on average 20–25 %, excess into every 1/f-dominated bin (measured);
// Hann sidelobes fall as 1/Δk⁶.
std::vector<double> hann_periodogram(const std::vector<double>& x, double t_samp) {
  const std::size_t n = x.size();
  double* in = fftw_alloc_real(n);
  fftw_complex* out = fftw_alloc_complex(n / 2 + 1);
  double sum_w2 = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const double w = 0.5 * (1 - std::cos(2 * std::numbers::pi * static_cast<double>(t) / static_cast<double>(n)));
    in[t] = w * x[t];
    sum_w2 += w * w;
  }
  fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  fftw_execute(plan);
  std::vector<double> pgram(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) pgram[k] = t_samp * (out[k][0] * out[k][0] + out[k][1] * out[k][1]) / sum_w2;
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  return pgram;
}

// Relative variance of the mean of K consecutive Hann periodogram ordinates, each
// I_k / P(f_k) ~ Exp(1): the taper mixes neighbouring DFT bins
// (X_k = Y_k/2 − Y_{k±1}/4), so ordinates 1 and 2 bins apart have power
// correlations |ρ₁|² = 4/9 and |ρ₂|² = 1/36.
double hann_band_mean_variance(std::size_t k) {
  const double kd = static_cast<double>(k);
  return (1 + 2 * (kd - 1) / kd * (4.0 / 9) + 2 * (kd - 2) / kd * (1.0 / 36)) / kd;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return ab / std::sqrt(aa * bb);
}

TEST(Noise, PeriodogramMatchesPsdWithinStatisticalError) {
  const NoiseParams params{.sigma2_k2 = 8.8e-10, .fknee_hz = 1.0, .sample_rate_hz = 50.0};
  const std::size_t n = std::size_t{1} << 18;
  const double t_samp = 1.0 / params.sample_rate_hz;
  const auto x = simulate_noise(params, n, RandomStream(7, 0, 0, 1));
  ASSERT_EQ(x.size(), n);
  const auto pgram = hann_periodogram(x, t_samp);

  // Logarithmic bands of ratio √2 from k = 32 (f ≈ 6 mHz) to Nyquist: the lowest
  // bins carry the window's leakage from the truncated 2n grid, and bands of at
  // least 14 bins keep the band mean close to Gaussian for the 5σ test. The
  // fknee = 1 Hz bin is k ≈ 5243, so the bands cover 1/f- and white-dominated parts.
  double chi2 = 0;
  int bands = 0;
  for (std::size_t lo = 32; lo < n / 2;) {
    const auto hi = std::min(n / 2, static_cast<std::size_t>(std::ceil(static_cast<double>(lo) * std::numbers::sqrt2)));
    double ratio = 0;
    for (std::size_t k = lo; k < hi; ++k)
      ratio += pgram[k] / params.psd(static_cast<double>(k) / (static_cast<double>(n) * t_samp));
    ratio /= static_cast<double>(hi - lo);
    const double sigma = std::sqrt(hann_band_mean_variance(hi - lo));
    EXPECT_NEAR(ratio, 1.0, 5 * sigma) << "band k = [" << lo << ", " << hi << ")";
    chi2 += (ratio - 1) * (ratio - 1) / (sigma * sigma);
    ++bands;
    lo = hi;
  }
  // χ² with `bands` degrees of freedom: mean B, standard deviation √(2B).
  EXPECT_GT(bands, 20);
  EXPECT_LT(chi2, bands + 5 * std::sqrt(2.0 * bands)) << bands << " bands";
}

// Issue 3's piece-wise stationary noise: f_knee alternating over intervals, each
// interval's periodogram follows its own PSD (and not its neighbour's).
TEST(Noise, AlternatingKneeFrequenciesShapeEachIntervalsSpectrum) {
  const std::size_t n = std::size_t{1} << 16;
  Scan scan;
  scan.nside = 1;
  scan.pixels.assign(4 * n, 0);
  scan.psi_rad.assign(4 * n, 0.0);
  scan.interval_begin = {0, n, 2 * n, 3 * n, 4 * n};
  const double fk[2] = {0.25, 2.0};
  std::vector<NoiseParams> models;
  for (int j = 0; j < 4; ++j) models.push_back({8.8e-10, fk[j % 2], 50.0});
  const SkyMaps sky{1, std::vector<double>(12), std::vector<double>(12), std::vector<double>(12)};
  const Observation obs = observe(scan, sky, models, 3, {3, 0, false, true});
  const double t_samp = 1.0 / 50.0;
  for (int j = 0; j < 4; ++j) {
    const std::vector<double> x(obs.tod.begin() + static_cast<long>(j * n), obs.tod.begin() + static_cast<long>((j + 1) * n));
    const auto pgram = hann_periodogram(x, t_samp);
    // One band well inside the 1/f part of both models: 0.05–0.1 Hz.
    const auto lo = static_cast<std::size_t>(0.05 * static_cast<double>(n) * t_samp);
    const auto hi = static_cast<std::size_t>(0.10 * static_cast<double>(n) * t_samp);
    double own = 0, other = 0;
    for (std::size_t k = lo; k < hi; ++k) {
      const double f = static_cast<double>(k) / (static_cast<double>(n) * t_samp);
      own += pgram[k] / models[static_cast<std::size_t>(j)].psd(f);
      other += pgram[k] / models[static_cast<std::size_t>(j + 1) % 4].psd(f);
    }
    own /= static_cast<double>(hi - lo);
    other /= static_cast<double>(hi - lo);
    const double sigma = std::sqrt(hann_band_mean_variance(hi - lo));
    EXPECT_NEAR(own, 1.0, 5 * sigma) << "interval " << j;
    // The neighbour's PSD is 64× (or 1/64) off at these frequencies.
    EXPECT_GT(std::abs(std::log(other)), 3.0) << "interval " << j;
  }
}

TEST(Noise, WhiteNoiseHasVarianceSigma2AndNoCorrelation) {
  const NoiseParams params{.sigma2_k2 = 8.8e-10, .fknee_hz = 0.0, .sample_rate_hz = 50.0};
  const std::size_t n = std::size_t{1} << 18;
  const auto x = simulate_noise(params, n, RandomStream(3, 1, 4, 1));
  double sum = 0, sum2 = 0, lag1 = 0;
  for (std::size_t t = 0; t < n; ++t) {
    sum += x[t];
    sum2 += x[t] * x[t];
    if (t + 1 < n) lag1 += x[t] * x[t + 1];
  }
  const double nd = static_cast<double>(n);
  const double s2 = params.sigma2_k2;
  EXPECT_NEAR(sum / nd, 0.0, 5 * std::sqrt(s2 / nd));
  // Var of Σx²/n for Gaussian samples: 2σ⁴/n.
  EXPECT_NEAR(sum2 / nd, s2, 5 * s2 * std::sqrt(2 / nd));
  EXPECT_NEAR(lag1 / (nd - 1), 0.0, 5 * s2 / std::sqrt(nd - 1));
}

TEST(Noise, PsdIsWhiteAboveTheKneeAndDoublesAtTheKnee) {
  const NoiseParams params{.sigma2_k2 = 2.0, .fknee_hz = 0.5, .sample_rate_hz = 10.0};
  const double white = params.sigma2_k2 / params.sample_rate_hz;  // σ² t_samp
  EXPECT_NEAR(params.psd(5.0e3), white, 1e-7 * white);
  EXPECT_NEAR(params.psd(0.5), 2 * white, 1e-12 * white);
  EXPECT_NEAR(params.psd(0.05), 101 * white, 1e-12 * white);
  EXPECT_TRUE(std::isinf(params.psd(0.0)));
  const NoiseParams flat{.sigma2_k2 = 2.0, .fknee_hz = 0.0, .sample_rate_hz = 10.0};
  EXPECT_EQ(flat.psd(0.0), white);
  EXPECT_EQ(flat.psd(1e-3), white);
}

TEST(Noise, ReturnsTheRequestedNumberOfFiniteSamples) {
  const NoiseParams params;
  const RandomStream stream(1, 2, 3, 4);
  EXPECT_TRUE(simulate_noise(params, 0, stream).empty());
  for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{1000}, std::size_t{1025}}) {
    const auto x = simulate_noise(params, n, stream);
    ASSERT_EQ(x.size(), n);
    for (double v : x) EXPECT_TRUE(std::isfinite(v));
  }
}

TEST(Noise, SameKeyGivesIdenticalNoise) {
  const NoiseParams params;
  const auto a = simulate_noise(params, 5000, RandomStream(11, 2, 3, 9));
  const auto b = simulate_noise(params, 5000, RandomStream(11, 2, 3, 9));
  EXPECT_EQ(a, b);
}

TEST(Noise, AnyThreadCountGivesTheSameBits) {
  // The draws and the spectrum's scaling are shared over threads, each value a
  // pure function of its index: 1, 2 and 3 threads add the same noise, with
  // α ≠ 2 and a floor so that every branch of the PSD is taken.
  const NoiseParams params{.sigma2_k2 = 8.8e-10, .fknee_hz = 0.7, .sample_rate_hz = 50.0, .alpha = 1.7, .fmin_hz = 0.01};
  const std::size_t n = 70001;  // odd, and not a power of two: a ragged last chunk per thread
  std::vector<double> one(n, 1.0);
  add_simulated_noise(params, one, RandomStream(3, 1, 4, 9), -0.5, 1);
  for (int threads : {2, 3}) {
    std::vector<double> more(n, 1.0);
    add_simulated_noise(params, more, RandomStream(3, 1, 4, 9), -0.5, threads);
    EXPECT_EQ(more, one) << threads << " threads";
  }
  EXPECT_NE(one, std::vector<double>(n, 1.0));
}

TEST(Noise, ChangingAnyKeyComponentGivesIndependentNoise) {
  // White noise, so independent draws have |correlation| ~ 1/√n.
  const NoiseParams params{.sigma2_k2 = 1.0, .fknee_hz = 0.0, .sample_rate_hz = 50.0};
  const std::size_t n = 1 << 15;
  const auto base = simulate_noise(params, n, RandomStream(11, 2, 3, 9));
  const RandomStream others[] = {RandomStream(12, 2, 3, 9), RandomStream(11, 3, 3, 9), RandomStream(11, 2, 4, 9),
                                 RandomStream(11, 2, 3, 10)};
  for (const auto& s : others) {
    const auto x = simulate_noise(params, n, s);
    EXPECT_NE(x, base);
    EXPECT_NEAR(correlation(x, base), 0.0, 5 / std::sqrt(static_cast<double>(n)));
  }
}

TEST(Noise, IntervalNoiseDependsOnlyOnItsKey) {
  // Interval 3 simulated alone, and inside a loop over intervals of other lengths
  // and noise models, with the same key (seed, realisation, 3, purpose).
  const NoiseParams params{.sigma2_k2 = 8.8e-10, .fknee_hz = 0.5, .sample_rate_hz = 50.0};
  const std::size_t len3 = 3000;
  const auto alone = simulate_noise(params, len3, RandomStream(5, 1, 3, 42));
  std::vector<std::vector<double>> loop;
  for (uint64_t j = 0; j < 6; ++j) {
    const NoiseParams pj{
        .sigma2_k2 = 8.8e-10, .fknee_hz = j == 3 ? 0.5 : 1.0 + static_cast<double>(j), .sample_rate_hz = 50.0};
    loop.push_back(simulate_noise(pj, j == 3 ? len3 : 1000 + 777 * j, RandomStream(5, 1, j, 42)));
  }
  EXPECT_EQ(loop[3], alone);
  EXPECT_NE(loop[2], loop[4]);
}

TEST(RandomStream, UniformsLieInTheOpenUnitIntervalWithMeanOneHalf) {
  const RandomStream s(1, 0, 0, 0);
  const uint64_t n = 1'000'000;
  double sum = 0, sum2 = 0;
  for (uint64_t i = 0; i < n; ++i) {
    const double u = s.uniform(i);
    ASSERT_GT(u, 0.0) << "i = " << i;
    ASSERT_LT(u, 1.0) << "i = " << i;
    sum += u;
    sum2 += (u - 0.5) * (u - 0.5);
  }
  const double nd = static_cast<double>(n);
  EXPECT_NEAR(sum / nd, 0.5, 5 * std::sqrt(1.0 / 12 / nd));
  // Var of the sample variance of U(0, 1): (μ₄ − σ⁴) / n = (1/80 − 1/144) / n = 1 / (180 n).
  EXPECT_NEAR(sum2 / nd, 1.0 / 12, 5 * std::sqrt(1.0 / 180 / nd));
}

// Inverse of mix64 (each step of SplitMix64's finaliser is a bijection), to aim a
// stream index at a chosen 64-bit mixed value.
constexpr uint64_t inverse_mod_2_64(uint64_t c) {
  uint64_t x = c;  // Newton: correct to 3, 6, 12, … bits for odd c
  for (int i = 0; i < 6; ++i) x *= 2 - c * x;
  return x;
}
constexpr uint64_t unmix64(uint64_t z) {
  z ^= (z >> 31) ^ (z >> 62);
  z *= inverse_mod_2_64(0x94d049bb133111ebull);
  z ^= (z >> 27) ^ (z >> 54);
  z *= inverse_mod_2_64(0xbf58476d1ce4e5b9ull);
  z ^= (z >> 30) ^ (z >> 60);
  return z - 0x9e3779b97f4a7c15ull;
}
static_assert(unmix64(mix64(0)) == 0 && unmix64(mix64(123456789)) == 123456789 && unmix64(mix64(~0ull)) == ~0ull);

TEST(RandomStream, UniformStaysInsideTheOpenIntervalAtTheExtremeBitPatterns) {
  // The index whose mixed value is all ones (largest 53-bit draw), and all zeros.
  // The key mirrors RandomStream's constructor.
  const uint64_t seed = 1, realisation = 0, interval = 0, purpose = 0;
  const uint64_t key = mix64(mix64(mix64(mix64(seed) ^ realisation) ^ interval) ^ purpose);
  const RandomStream s(seed, realisation, interval, purpose);
  const double top = s.uniform(unmix64(key ^ unmix64(~0ull)));
  const double bottom = s.uniform(unmix64(key ^ unmix64(0)));
  EXPECT_LT(top, 1.0);
  EXPECT_GT(top, 1.0 - 1e-15);
  EXPECT_GT(bottom, 0.0);
  EXPECT_LT(bottom, 1e-15);
}

TEST(RandomStream, NormalPairsHaveZeroMeanUnitVarianceAndIndependentMembers) {
  const RandomStream s(2, 0, 0, 0);
  const uint64_t pairs = 500'000;
  double sum = 0, sum2 = 0, sum4 = 0, cross = 0;
  for (uint64_t i = 0; i < pairs; ++i) {
    double a, b;
    s.normal_pair(i, a, b);
    sum += a + b;
    sum2 += a * a + b * b;
    sum4 += a * a * a * a + b * b * b * b;
    cross += a * b;
  }
  const double n = 2.0 * static_cast<double>(pairs);
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2 / n));
  // E x⁴ = 3, Var x⁴ = 105 − 9 = 96.
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96 / n));
  EXPECT_NEAR(cross / (n / 2), 0.0, 5 / std::sqrt(n / 2));
}

TEST(RandomStream, DrawsArePureFunctionsOfKeyAndIndex) {
  const RandomStream s(9, 8, 7, 6);
  std::vector<double> forward;
  for (uint64_t i = 0; i < 100; ++i) forward.push_back(s.uniform(i));
  for (uint64_t i = 100; i-- > 0;) EXPECT_EQ(RandomStream(9, 8, 7, 6).uniform(i), forward[i]);
  EXPECT_NE(RandomStream(9, 8, 7, 5).uniform(0), forward[0]);
}

}  // namespace
}  // namespace mm::sim
