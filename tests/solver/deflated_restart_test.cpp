// The single-right-hand-side two-level solve (deflated_restart.hpp): PCG's own
// products give A V, the harvested Z_D deflates the rest of the same solve.
#include "solver/deflated_restart.hpp"

#include <gtest/gtest.h>

#include "tiny_problem.hpp"

namespace mm {
namespace {

// A slowly swept ring (20 samples per pixel, I Q U) with small eigenvalues
// that slow M_BD down: the regime a harvest is for.
struct SlowProblem {
  test::TinyProblem pb{{40000}, 300, 3, 500, 1, 0, 11, 20};
  BlockDiagonal bd = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  std::vector<double> b = test::random_vector(pb.a->rows(), 3);
};

// `iterations` of M_BD PCG that cannot converge, its Lanczos vectors and products kept.
SolveResult harvest(const SlowProblem& f, int iterations) {
  PcgOptions o;
  o.keep_lanczos_vectors = true;
  o.keep_lanczos_products = true;
  return pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-30, iterations}, nullptr, o);
}

double relative_distance(const std::vector<double>& x, const std::vector<double>& y) {
  return (test::as_eigen(x) - test::as_eigen(y)).norm() / test::as_eigen(y).norm();
}

TEST(Pcg, KeptLanczosProductsAreTheProductsOfTheLanczosVectors) {
  SlowProblem f;
  const auto res = harvest(f, 40);
  ASSERT_EQ(res.lanczos_products.size(), 40u);
  ASSERT_GE(res.lanczos_vectors.size(), 40u);
  std::vector<double> av(f.b.size());
  for (std::size_t i = 0; i < 40; ++i) {
    f.pb.a->apply(res.lanczos_vectors[i], av);
    EXPECT_LT(relative_distance(res.lanczos_products[i], av), 1e-9) << "v_" << i;
  }
}

TEST(LanczosRitz, WithProductsGivesAZOfTheRitzVectors) {
  SlowProblem f;
  const auto res = harvest(f, 60);
  const RitzSpace rs = lanczos_ritz(res, *f.pb.domain, {0.3, 0});
  ASSERT_GT(rs.z.dim(), 0u);
  const std::size_t n = rs.z.rows();
  ASSERT_EQ(rs.az.size(), n * rs.z.dim());
  std::vector<double> az(n);
  for (std::size_t j = 0; j < rs.z.dim(); ++j) {
    f.pb.a->apply(rs.z.column(j), az);
    const std::vector<double> given(rs.az.begin() + static_cast<std::ptrdiff_t>(j * n),
                                    rs.az.begin() + static_cast<std::ptrdiff_t>((j + 1) * n));
    EXPECT_LT(relative_distance(given, az), 1e-8) << "column " << j;
  }
}

// In exact arithmetic the restart's iterates stay in M_BD's Krylov space of
// one or two more dimensions (Z_D lies in it, and so does every application
// of the two-level M to it), where CG's iterate is A-norm optimal: a harvest
// from the same solve cannot beat M_BD by more than that (docs/two_level.md,
// "A single right-hand side"). What it must do is lose (almost) nothing.
TEST(DeflatedRestart, ConvergesToTheMbdSolutionWithinAFewIterationsOfMbd) {
  SlowProblem f;
  const StoppingCriterion stop{1e-8, 5000};
  const auto bd = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, stop);
  ASSERT_TRUE(bd.converged());
  const auto rr = deflated_restart_pcg(*f.pb.a, f.bd, f.b, stop, {100, {0.2, 0}});
  ASSERT_TRUE(rr.solve.converged());
  EXPECT_TRUE(rr.restarted);
  EXPECT_EQ(rr.harvest_iterations, 100);
  EXPECT_GT(rr.dim_z, 0u);
  EXPECT_EQ(rr.solve.rel_residual.size(), static_cast<std::size_t>(rr.solve.iterations) + 1);
  EXPECT_LE(rr.solve.iterations, bd.iterations + bd.iterations / 50 + 5) << "M_BD " << bd.iterations << ", dim Z " << rr.dim_z;
  EXPECT_GE(rr.solve.iterations, bd.iterations - 2) << "M_BD " << bd.iterations << ", dim Z " << rr.dim_z;
  EXPECT_LT(rr.solve.true_rel_residual, 2e-8);
  // The I monopole is almost unconstrained (A 1_I ≈ 0): compare the maps
  // through the residual they leave and their distance in the A-norm's sense.
  EXPECT_LT(relative_distance(rr.solve.x, bd.x), 1e-3);
}

TEST(DeflatedRestart, AHarvestLongerThanTheSolveIsPlainMbd) {
  SlowProblem f;
  const StoppingCriterion stop{1e-6, 5000};
  const auto bd = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, stop);
  const auto rr = deflated_restart_pcg(*f.pb.a, f.bd, f.b, stop, {bd.iterations + 10, {0.2, 0}});
  EXPECT_FALSE(rr.restarted);
  EXPECT_EQ(rr.dim_z, 0u);
  EXPECT_EQ(rr.solve.iterations, bd.iterations);
  EXPECT_EQ(rr.solve.x, bd.x);  // bit for bit: the same iterations
}

TEST(DeflatedRestart, NoRitzValueBelowEpsTolGoesOnWithMbd) {
  SlowProblem f;
  const StoppingCriterion stop{1e-6, 5000};
  const auto rr = deflated_restart_pcg(*f.pb.a, f.bd, f.b, stop, {50, {1e-12, 0}});
  EXPECT_FALSE(rr.restarted);
  EXPECT_FALSE(rr.fallback.empty());
  EXPECT_TRUE(rr.solve.converged());
  EXPECT_EQ(rr.solve.rel_residual.size(), static_cast<std::size_t>(rr.solve.iterations) + 1);
}

}  // namespace
}  // namespace mm
