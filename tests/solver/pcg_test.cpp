#include "solver/pcg.hpp"

#include <gtest/gtest.h>

#include "solver/block_diagonal.hpp"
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
}

TEST(Pcg, ZeroRightHandSideGivesZeroAtOnce) {
  test::TinyProblem pb({300}, 20, 1, 8);
  const BlockDiagonal m = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  const std::vector<double> b(pb.a->rows(), 0.0);
  const SolveResult res = pcg(*pb.a, m, b, *pb.domain, {});
  EXPECT_TRUE(res.converged());
  EXPECT_EQ(res.iterations, 0);
  for (double v : res.x) EXPECT_EQ(v, 0.0);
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
}

}  // namespace
}  // namespace mm
