// The deflated start x₀ = Z E⁻¹ Zᵀ b and why two-level solves use it with
// A-DEF2 (docs/two_level.md, "The deflated start").
#include <gtest/gtest.h>

#include "solver/pcg.hpp"
#include "solver/two_level.hpp"
#include "two_level_problems.hpp"

namespace mm {
namespace {

// One slowly swept interval, Z_S the near-null I monopole (two_level_problems.hpp).
using test::MonopoleProblem;

TEST(Pcg, AStartingGuessThatSolvesTheSystemStopsAtIterationZero) {
  MonopoleProblem f;
  const auto ref = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-12, 5000});
  ASSERT_TRUE(ref.converged());
  PcgOptions o;
  o.x0 = ref.x;
  const auto res = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-9, 10}, nullptr, o);
  EXPECT_TRUE(res.converged());
  EXPECT_EQ(res.iterations, 0);
  EXPECT_LT(res.rel_residual.front(), 1e-9);
}

TEST(Pcg, ARandomStartReachesTheSameSolutionAsTheZeroStart) {
  test::TinyProblem pb({300, 250, 400, 350}, 40, 3, 24);
  const auto bd = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  const auto b = test::random_vector(pb.a->rows(), 21);
  const auto from_zero = pcg(*pb.a, bd, b, *pb.domain, {1e-11, 2000});
  const auto x0 = test::random_vector(pb.a->rows(), 22);
  PcgOptions o;
  o.x0 = x0;
  const auto from_x0 = pcg(*pb.a, bd, b, *pb.domain, {1e-11, 2000}, nullptr, o);
  ASSERT_TRUE(from_zero.converged());
  ASSERT_TRUE(from_x0.converged());
  EXPECT_GT(from_x0.rel_residual.front(), 1.0);  // ‖b − A x₀‖/‖b‖, not 1
  EXPECT_LT((test::as_eigen(from_x0.x) - test::as_eigen(from_zero.x)).norm(),
            1e-8 * test::as_eigen(from_zero.x).norm());
  PcgOptions short_guess;
  short_guess.x0 = std::span<const double>(x0).first(3);
  EXPECT_THROW(pcg(*pb.a, bd, b, *pb.domain, {1e-6, 10}, nullptr, short_guess), std::invalid_argument);
}

TEST(TwoLevel, TheDeflatedStartLeavesAResidualOrthogonalToZ) {
  MonopoleProblem f;
  const auto tl = TwoLevel::build(f.bd, f.z, *f.pb.a, DeflationVariant::adef2);
  const auto x0 = tl->deflated_start(f.b);
  std::vector<double> r(f.b.size());
  f.pb.a->apply(x0, r);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = f.b[i] - r[i];
  std::vector<double> ztr(1), ztb(1);
  f.z.apply_transpose_local(r, *f.pb.domain, ztr);
  f.z.apply_transpose_local(f.b, *f.pb.domain, ztb);
  EXPECT_LT(std::abs(ztr[0]), 1e-9 * std::abs(ztb[0]));
}

TEST(TwoLevel, Adef1FromZeroStallsOnANearNullMonopoleWhereMbdConverges) {
  // The failure the deflated start fixes: A-DEF1 is not symmetric, and with
  // E = 1ᵀ A 1 ≈ 0 CG's short recurrence stops converging (issue 15, case 2).
  MonopoleProblem f;
  const auto bd = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-6, 5000});
  ASSERT_TRUE(bd.converged());
  const auto tl = TwoLevel::build(f.bd, f.z, *f.pb.a, DeflationVariant::adef1);
  const auto res = pcg(*f.pb.a, *tl, f.b, *f.pb.domain, {1e-6, 2 * bd.iterations});
  EXPECT_FALSE(res.converged()) << res.iterations << " iterations against M_BD's " << bd.iterations;
}

TEST(TwoLevel, Adef2FromTheDeflatedStartConvergesWithinMbdIterationsOnANearNullMonopole) {
  MonopoleProblem f;
  const auto bd = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-6, 5000});
  ASSERT_TRUE(bd.converged());
  for (auto storage : {CoarseStorage::float32, CoarseStorage::float64}) {
    const auto tl = TwoLevel::build(f.bd, f.z, *f.pb.a, DeflationVariant::adef2, storage);
    const auto x0 = tl->deflated_start(f.b);
    PcgOptions o;
    o.x0 = x0;
    const auto res = pcg(*f.pb.a, *tl, f.b, *f.pb.domain, {1e-6, 5000}, nullptr, o);
    ASSERT_TRUE(res.converged()) << to_string(storage);
    EXPECT_LE(res.iterations, 1.1 * bd.iterations) << to_string(storage) << ": M_BD " << bd.iterations;
    EXPECT_LT(res.true_rel_residual, 2e-6) << to_string(storage);
  }
}

}  // namespace
}  // namespace mm
