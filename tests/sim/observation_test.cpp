// Observation: d = P x + n, with the pointing model I + Q cos 2ψ + U sin 2ψ and
// each interval's noise drawn from its own keyed stream.
#include "sim/observation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace mm::sim {
namespace {

// The stream purpose observe() uses for noise (sim/observation.cpp: "noise" in ASCII).
constexpr uint64_t kNoisePurpose = 0x6e6f697365;

// An nside-2 sky (48 pixels) with distinct I, Q, U of order 1.
SkyMaps small_sky() {
  SkyMaps s;
  s.nside = 2;
  for (int p = 0; p < 48; ++p) {
    s.i.push_back(1.0 + 0.1 * p);
    s.q.push_back(std::sin(0.7 * p));
    s.u.push_back(std::cos(1.3 * p) - 0.2);
  }
  return s;
}

// A scan of the nside-2 sky in three intervals of 300, 517 and 183 samples,
// with arbitrary pixels and angles.
Scan small_scan(std::vector<std::size_t> lengths = {300, 517, 183}) {
  Scan scan;
  scan.nside = 2;
  scan.interval_begin = {0};
  for (std::size_t len : lengths) scan.interval_begin.push_back(scan.interval_begin.back() + len);
  for (std::size_t t = 0; t < scan.interval_begin.back(); ++t) {
    scan.pixels.push_back(static_cast<int64_t>((t * 7 + t / 5) % 48));
    scan.psi_rad.push_back(0.37 * static_cast<double>(t));
  }
  return scan;
}

std::vector<NoiseParams> three_noise_models() {
  return {NoiseParams{.sigma2_k2 = 8.8e-10, .fknee_hz = 1.0, .sample_rate_hz = 50.0},
          NoiseParams{.sigma2_k2 = 2.0e-9, .fknee_hz = 0.5, .sample_rate_hz = 50.0},
          NoiseParams{.sigma2_k2 = 5.0e-10, .fknee_hz = 0.0, .sample_rate_hz = 50.0}};
}

std::vector<double> slice(const std::vector<double>& v, std::size_t b, std::size_t e) {
  return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(b), v.begin() + static_cast<std::ptrdiff_t>(e));
}

const TodOptions kSignalOnly{.seed = 1, .realisation = 0, .signal = true, .noise = false};

TEST(Observation, SignalIsIPlusQCos2PsiPlusUSin2Psi) {
  const SkyMaps sky = small_sky();
  const Scan scan = small_scan();
  const Observation obs = observe(scan, sky, three_noise_models(), 3, kSignalOnly);
  ASSERT_EQ(obs.tod.size(), scan.n_samples());
  for (std::size_t t = 0; t < scan.n_samples(); ++t) {
    const auto p = static_cast<std::size_t>(scan.pixels[t]);
    const double psi = scan.psi_rad[t];
    EXPECT_NEAR(obs.tod[t], sky.i[p] + sky.q[p] * std::cos(2 * psi) + sky.u[p] * std::sin(2 * psi), 1e-14)
        << "t = " << t;
  }
}

TEST(Observation, PolariserAtZero45And90DegreesSeesIPlusQIPlusUAndIMinusQ) {
  const SkyMaps sky = small_sky();
  Scan scan;
  scan.nside = 2;
  scan.pixels = {5, 5, 5, 17};
  scan.psi_rad = {0.0, std::numbers::pi / 4, std::numbers::pi / 2, 3 * std::numbers::pi / 4};
  scan.interval_begin = {0, 4};
  const Observation obs = observe(scan, sky, {NoiseParams{}}, 3, kSignalOnly);
  EXPECT_NEAR(obs.tod[0], sky.i[5] + sky.q[5], 1e-15);
  EXPECT_NEAR(obs.tod[1], sky.i[5] + sky.u[5], 1e-15);
  EXPECT_NEAR(obs.tod[2], sky.i[5] - sky.q[5], 1e-15);
  EXPECT_NEAR(obs.tod[3], sky.i[17] - sky.u[17], 1e-15);
}

TEST(Observation, TotalIntensityIgnoresQAndU) {
  const SkyMaps sky = small_sky();
  const Scan scan = small_scan();
  const Observation obs = observe(scan, sky, three_noise_models(), 1, kSignalOnly);
  EXPECT_EQ(obs.n_stokes, 1);
  for (std::size_t t = 0; t < scan.n_samples(); ++t)
    EXPECT_EQ(obs.tod[t], sky.i[static_cast<std::size_t>(scan.pixels[t])]) << "t = " << t;
}

TEST(Observation, KeepsTheScanAndTheNoiseModels) {
  const Scan scan = small_scan();
  const auto noise = three_noise_models();
  const Observation obs = observe(scan, small_sky(), noise, 3, kSignalOnly);
  EXPECT_EQ(obs.n_stokes, 3);
  EXPECT_EQ(obs.scan.nside, scan.nside);
  EXPECT_EQ(obs.scan.pixels, scan.pixels);
  EXPECT_EQ(obs.scan.psi_rad, scan.psi_rad);
  EXPECT_EQ(obs.scan.interval_begin, scan.interval_begin);
  ASSERT_EQ(obs.noise.size(), noise.size());
  for (std::size_t j = 0; j < noise.size(); ++j) {
    EXPECT_EQ(obs.noise[j].sigma2_k2, noise[j].sigma2_k2);
    EXPECT_EQ(obs.noise[j].fknee_hz, noise[j].fknee_hz);
  }
}

TEST(Observation, NoiseOfEachIntervalIsItsOwnKeyedRealisation) {
  // Without signal, interval j holds simulate_noise(noise[j], length_j) from the
  // stream (seed, realisation, j, "noise"): nothing depends on the other intervals.
  const Scan scan = small_scan();
  const auto noise = three_noise_models();
  const TodOptions opt{.seed = 77, .realisation = 4, .signal = false, .noise = true};
  const Observation obs = observe(scan, small_sky(), noise, 3, opt);
  for (std::size_t j = 0; j < scan.n_intervals(); ++j) {
    const std::size_t b = scan.interval_begin[j], e = scan.interval_begin[j + 1];
    const auto expected = simulate_noise(noise[j], e - b, RandomStream(opt.seed, opt.realisation, j, kNoisePurpose));
    EXPECT_EQ(slice(obs.tod, b, e), expected) << "interval " << j;
  }
}

TEST(Observation, IntervalNoiseDoesNotDependOnTheOtherIntervals) {
  // Interval 1 keeps its length and model; its neighbours change length.
  const auto noise = three_noise_models();
  const TodOptions opt{.seed = 3, .realisation = 1, .signal = false, .noise = true};
  const Scan a = small_scan({300, 517, 183}), b = small_scan({64, 517, 1000});
  const Observation oa = observe(a, small_sky(), noise, 3, opt), ob = observe(b, small_sky(), noise, 3, opt);
  EXPECT_EQ(slice(oa.tod, 300, 817), slice(ob.tod, 64, 581));
  EXPECT_NE(slice(oa.tod, 0, 64), slice(ob.tod, 0, 64));  // interval 0's length changed its draw
}

TEST(Observation, SignalAndNoiseAdd) {
  const Scan scan = small_scan();
  const SkyMaps sky = small_sky();
  const auto noise = three_noise_models();
  const TodOptions both{.seed = 9, .realisation = 2, .signal = true, .noise = true};
  TodOptions noise_only = both;
  noise_only.signal = false;
  TodOptions signal_only = both;
  signal_only.noise = false;
  const auto d = observe(scan, sky, noise, 3, both).tod;
  const auto n = observe(scan, sky, noise, 3, noise_only).tod;
  const auto s = observe(scan, sky, noise, 3, signal_only).tod;
  for (std::size_t t = 0; t < d.size(); ++t) ASSERT_EQ(d[t], s[t] + n[t]) << "t = " << t;
  const TodOptions none{.seed = 9, .realisation = 2, .signal = false, .noise = false};
  for (double v : observe(scan, sky, noise, 3, none).tod) ASSERT_EQ(v, 0.0);
}

TEST(Observation, RealisationAndSeedChangeTheNoise) {
  const Scan scan = small_scan();
  const auto noise = three_noise_models();
  const TodOptions base{.seed = 5, .realisation = 0, .signal = false, .noise = true};
  TodOptions other_realisation = base;
  other_realisation.realisation = 1;
  TodOptions other_seed = base;
  other_seed.seed = 6;
  const auto n0 = observe(scan, small_sky(), noise, 3, base).tod;
  EXPECT_EQ(observe(scan, small_sky(), noise, 3, base).tod, n0);
  const auto n1 = observe(scan, small_sky(), noise, 3, other_realisation).tod;
  const auto n2 = observe(scan, small_sky(), noise, 3, other_seed).tod;
  std::size_t same1 = 0, same2 = 0;
  for (std::size_t t = 0; t < n0.size(); ++t) {
    same1 += n1[t] == n0[t];
    same2 += n2[t] == n0[t];
  }
  EXPECT_EQ(same1, 0u);
  EXPECT_EQ(same2, 0u);
}

TEST(Observation, RejectsASkyAtAnotherNsideAndAWrongNumberOfNoiseModels) {
  const Scan scan = small_scan();
  SkyMaps finer = small_sky();
  finer.nside = 4;
  EXPECT_THROW(observe(scan, finer, three_noise_models(), 3, kSignalOnly), std::invalid_argument);
  auto two = three_noise_models();
  two.pop_back();
  EXPECT_THROW(observe(scan, small_sky(), two, 3, kSignalOnly), std::invalid_argument);
  auto four = three_noise_models();
  four.push_back(NoiseParams{});
  EXPECT_THROW(observe(scan, small_sky(), four, 3, kSignalOnly), std::invalid_argument);
}

}  // namespace
}  // namespace mm::sim
