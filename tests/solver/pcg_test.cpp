#include "solver/pcg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <cmath>

#include "solver/block_diagonal.hpp"
#include "solver/fft_plans.hpp"
#include "solver/inverse_noise.hpp"
#include "solver/system_matrix.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

class Recorder final : public IterationObserver {
 public:
  void on_iteration(int it, double r) override { seen.emplace_back(it, r); }
  std::vector<std::pair<int, double>> seen;
};

TEST(Pcg, ConvergesToTheDenseSolution) {
  test::TinyProblem pb({800, 500}, 40, 3, 32);
  const auto blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  const BlockDiagonal m = BlockDiagonal::from(blocks);
  const auto b = test::random_vector(pb.a->rows(), 5);
  Recorder rec;
  const SolveResult res = pcg(*pb.a, m, b, *pb.domain, {1e-10, 500}, &rec);
  ASSERT_TRUE(res.converged()) << to_string(res.reason);
  const Eigen::VectorXd want = pb.dense_a().ldlt().solve(test::as_eigen(b));
  const Eigen::VectorXd got = test::as_eigen(res.x);
  EXPECT_LT((got - want).norm(), 1e-7 * want.norm());
  EXPECT_LT(res.true_rel_residual, 1e-9);
  // The history starts at 1, has one entry per iteration, ends below tolerance,
  // and the observer saw every iteration.
  ASSERT_EQ(res.rel_residual.size(), static_cast<std::size_t>(res.iterations) + 1);
  EXPECT_DOUBLE_EQ(res.rel_residual.front(), 1.0);
  EXPECT_LT(res.rel_residual.back(), 1e-10);
  ASSERT_EQ(rec.seen.size(), static_cast<std::size_t>(res.iterations));
  EXPECT_DOUBLE_EQ(rec.seen.back().second, res.rel_residual.back());
  EXPECT_EQ(res.alpha.size(), static_cast<std::size_t>(res.iterations));
}

TEST(Pcg, StopsAtMaxIterationsAndSaysSo) {
  test::TinyProblem pb({800}, 40, 3, 32);
  const BlockDiagonal m = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  const auto b = test::random_vector(pb.a->rows(), 5);
  const SolveResult res = pcg(*pb.a, m, b, *pb.domain, {1e-14, 3});
  EXPECT_EQ(res.reason, StopReason::max_iterations);
  EXPECT_EQ(res.iterations, 3);
  EXPECT_FALSE(res.converged());
  EXPECT_NE(res.detail.find("max_iterations = 3"), std::string::npos) << res.detail;
}

TEST(Pcg, ZeroRightHandSideGivesZeroAtOnce) {
  test::TinyProblem pb({300}, 20, 1, 8);
  const BlockDiagonal m = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  const std::vector<double> b(pb.a->rows(), 0.0);
  const SolveResult res = pcg(*pb.a, m, b, *pb.domain, {});
  EXPECT_TRUE(res.converged());
  EXPECT_EQ(res.iterations, 0);
  for (double v : res.x) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(res.rel_residual.front(), 0.0);  // not 1: there is nothing left to reduce
  EXPECT_NE(res.detail.find("b = 0"), std::string::npos) << res.detail;
}

TEST(Pcg, ANonFiniteRightHandSideIsNamedAsSuchNotAsTheFaultOfThePreconditioner) {
  test::TinyProblem pb({300}, 20, 1, 8);
  const BlockDiagonal m = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    std::vector<double> b = test::random_vector(pb.a->rows(), 4);
    b[7] = bad;
    const SolveResult res = pcg(*pb.a, m, b, *pb.domain, {});
    EXPECT_EQ(res.reason, StopReason::breakdown);
    EXPECT_EQ(res.iterations, 0);
    EXPECT_NE(res.detail.find("right-hand side b has a non-finite value"), std::string::npos) << res.detail;
    EXPECT_EQ(res.detail.find("preconditioner"), std::string::npos) << res.detail;
  }
}

// −I: pᵀAp < 0 on the first step.
class NegativeIdentity final : public LinearOperator {
 public:
  explicit NegativeIdentity(std::size_t n) : n_(n) {}
  std::size_t rows() const override { return n_; }
  std::size_t cols() const override { return n_; }

 private:
  void apply_impl(std::span<const double> x, std::span<double> y) const override {
    for (std::size_t i = 0; i < n_; ++i) y[i] = -x[i];
  }
  std::size_t n_;
};

TEST(Pcg, ReportsBreakdownWhenTheOperatorIsNotPositiveDefinite) {
  SerialCommunicator comm;
  const PixelDomain d({0, 1, 2}, 1, comm);
  const std::vector<double> b{1, 2, 3};
  const SolveResult res = pcg(NegativeIdentity(3), IdentityPreconditioner(3), b, d, {});
  EXPECT_EQ(res.reason, StopReason::breakdown);
  EXPECT_NE(res.detail.find("pᵀAp"), std::string::npos) << res.detail;
}

// A band-limited N⁻¹ whose Toeplitz row [1, −0.3, −0.3, …] (λ = 8) is not
// positive definite (its symbol at f = 0 is 1 − 2·8·0.3 < 0): on a scan that
// dwells on each pixel, A = Pᵀ N⁻¹ P has negative eigenvalues, and PCG must
// say so instead of returning a meaningless map.
TEST(Pcg, ReportsBreakdownForABandLimitedInverseNoiseThatIsNotPositiveDefinite) {
  const test::TinyData data = test::tiny_data({600}, 30, 3, 20);
  SerialCommunicator comm;
  FftPlanCache plans;
  const Pointing pointing = Pointing::build(data.sky_pixel, data.psi, 1, data.n_sky);
  std::vector<double> row(9, -0.3);
  row[0] = 1.0;
  const InverseNoise noise(data.interval_begin, {row}, plans);
  const PixelDomain domain(pointing.sky_pixels(), 1, comm);
  const SystemMatrix a(pointing, noise, domain);
  // The set-up is what it claims: A is indefinite.
  const Eigen::MatrixXd p = test::dense_pointing(pointing);
  const Eigen::MatrixXd dense = p.transpose() * test::dense_inverse_noise(noise) * p;
  ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues().minCoeff(), 0.0);
  const auto b = test::random_vector(a.rows(), 3);
  const SolveResult res = pcg(a, IdentityPreconditioner(a.rows()), b, domain, {1e-10, 500});
  EXPECT_EQ(res.reason, StopReason::breakdown);
  EXPECT_EQ(to_string(res.reason), "breakdown");
  EXPECT_FALSE(res.converged());
  EXPECT_LT(res.iterations, 500);
  EXPECT_NE(res.detail.find("pᵀAp"), std::string::npos) << res.detail;
}

// A rotation by 1.2 rad: pᵀAp = cos(1.2) ‖p‖² > 0 every step, but A is not
// symmetric, so CG's residual grows instead of falling. The best residual
// stays 1: the stagnation rule stops the solve after exactly one window.
class Rotation final : public LinearOperator {
 public:
  std::size_t rows() const override { return 2; }
  std::size_t cols() const override { return 2; }

 private:
  void apply_impl(std::span<const double> x, std::span<double> y) const override {
    const double c = std::cos(1.2), s = std::sin(1.2);
    y[0] = c * x[0] - s * x[1];
    y[1] = s * x[0] + c * x[1];
  }
};

TEST(Pcg, StopsOnStagnationAfterOneWindowWithoutProgress) {
  SerialCommunicator comm;
  const PixelDomain d({0, 1}, 1, comm);
  const std::vector<double> b{1, 0};
  StoppingCriterion stop{1e-8, 1000, 25};
  const SolveResult res = pcg(Rotation(), IdentityPreconditioner(2), b, d, stop);
  EXPECT_EQ(res.reason, StopReason::stagnation);
  EXPECT_EQ(to_string(res.reason), "stagnation");
  EXPECT_EQ(res.iterations, 25);
  EXPECT_NE(res.detail.find("25 iterations"), std::string::npos) << res.detail;
  // Without the rule the same solve runs to max_iterations.
  stop.stagnation_window = 0;
  const SolveResult off = pcg(Rotation(), IdentityPreconditioner(2), b, d, stop);
  EXPECT_EQ(off.reason, StopReason::max_iterations);
  EXPECT_EQ(off.iterations, 1000);
}

TEST(Pcg, SteadyProgressIsNotStagnation) {
  test::TinyProblem pb({800, 500}, 40, 3, 32);
  const BlockDiagonal m = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  const auto b = test::random_vector(pb.a->rows(), 5);
  const SolveResult plain = pcg(*pb.a, m, b, *pb.domain, {1e-10, 500});
  ASSERT_TRUE(plain.converged());
  // A window shorter than the solve, but each window still brings > 1 %.
  const SolveResult watched = pcg(*pb.a, m, b, *pb.domain, {1e-10, 500, 5});
  EXPECT_TRUE(watched.converged()) << watched.detail;
  EXPECT_EQ(watched.iterations, plain.iterations);
  EXPECT_TRUE(watched.detail.empty());
}

// M = −I: rᵀM r < 0, the preconditioner (not A) is at fault.
class NegativePreconditioner final : public Preconditioner {
 public:
  std::size_t rows() const override { return 3; }
  std::size_t cols() const override { return 3; }
  std::string name() const override { return "negative"; }

 private:
  void apply_impl(std::span<const double> r, std::span<double> z) const override {
    for (std::size_t i = 0; i < 3; ++i) z[i] = -r[i];
  }
};

TEST(Pcg, ReportsBreakdownWhenThePreconditionerIsNotPositiveDefinite) {
  SerialCommunicator comm;
  const PixelDomain d({0, 1, 2}, 1, comm);
  const std::vector<double> b{1, 2, 3};
  const SolveResult res = pcg(NegativeIdentity(3), NegativePreconditioner(), b, d, {});
  EXPECT_EQ(res.reason, StopReason::breakdown);
  EXPECT_EQ(res.iterations, 0);
  EXPECT_NE(res.detail.find("preconditioner"), std::string::npos) << res.detail;
}

}  // namespace
}  // namespace mm
