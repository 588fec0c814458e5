#include "sim/noise_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mm::sim {
namespace {

// On 20 simulated realisations (2^16 samples at 50 Hz, about 22 minutes) the
// fitted σ², f_knee and α fall within 2 of their own standard errors of the
// truth in at least 90 % of the 60 cases, and none beyond 4: the estimates are
// unbiased and their errors honest (the paper's model, α = 2, and α = 1.3).
TEST(NoiseFit, RecoversTheSimulatedParametersWithinTheirErrors) {
  for (const double alpha : {2.0, 1.3}) {
    NoiseParams truth{2.5e-9, 0.4, 50, alpha, 0};
    int within2 = 0, cases = 0;
    double worst = 0;
    for (uint64_t r = 0; r < 20; ++r) {
      const std::vector<double> tod = simulate_noise(truth, 1 << 16, RandomStream(3, r, 0, 11));
      const NoiseFit fit = fit_noise(tod, truth.sample_rate_hz);
      ASSERT_TRUE(fit.converged) << "realisation " << r;
      const double z[3] = {(fit.params.sigma2_k2 - truth.sigma2_k2) / fit.sigma2_error,
                           (fit.params.fknee_hz - truth.fknee_hz) / fit.fknee_error,
                           (fit.params.alpha - truth.alpha) / fit.alpha_error};
      for (const double v : z) {
        ++cases;
        within2 += std::abs(v) < 2;
        worst = std::max(worst, std::abs(v));
      }
    }
    EXPECT_GE(within2, 54) << "alpha " << alpha << ": " << within2 << " of " << cases << " within 2 sigma";
    EXPECT_LT(worst, 4.0) << "alpha " << alpha;
  }
}

TEST(NoiseFit, WhiteNoiseGivesALowKnee) {
  const NoiseParams truth{1.0, 0.0, 100, 2, 0};
  const NoiseFit fit = fit_noise(simulate_noise(truth, 1 << 15, RandomStream(1, 0, 0, 5)), 100);
  EXPECT_NEAR(fit.params.sigma2_k2, 1.0, 4 * fit.sigma2_error);
  EXPECT_LT(fit.params.fknee_hz, 0.1);  // no knee in the band worth the name
}

TEST(NoiseFit, RefusesTooFewOrNonFiniteSamples) {
  EXPECT_THROW(fit_noise(std::vector<double>(10, 1.0), 50), std::invalid_argument);
  std::vector<double> bad(1000, 0.0);
  bad[7] = std::nan("");
  EXPECT_THROW(fit_noise(bad, 50), std::invalid_argument);
  EXPECT_THROW(fit_noise(std::vector<double>(1000, 0.0), 0), std::invalid_argument);
}

}  // namespace
}  // namespace mm::sim
