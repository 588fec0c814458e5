#include "solver/ritz.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/block_diagonal.hpp"
#include "solver/ritz_accumulator.hpp"
#include "solver/two_level.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

struct Fixture {
  // A scan-like problem (8 samples per pixel, pixels swept in order): 1/f noise
  // leaves M_BD A a few small eigenvalues, as in the paper's figure 1.
  test::TinyProblem pb{{1600, 1200}, 20, 3, 64, 1, 0, 11, 8};
  BlockDiagonal bd = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  std::vector<double> b = test::random_vector(pb.a->rows(), 4);

  // Eigenvalues of M_BD A, ascending (real: similar to M^½ A M^½).
  Eigen::VectorXd dense_eigenvalues() const {
    const Eigen::MatrixXd a = pb.dense_a();
    Eigen::MatrixXd m(a.rows(), a.cols());
    std::vector<double> e(static_cast<std::size_t>(a.rows())), y(e.size());
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      std::fill(e.begin(), e.end(), 0.0);
      e[static_cast<std::size_t>(j)] = 1;
      bd.apply(e, y);
      m.col(j) = test::as_eigen(y);
    }
    Eigen::VectorXd ev = Eigen::EigenSolver<Eigen::MatrixXd>(m * a).eigenvalues().real();
    std::sort(ev.data(), ev.data() + ev.size());
    return ev;
  }

  // ‖M A u − λ u‖ / ‖u‖.
  double residual(const std::vector<double>& u, double lam) const {
    std::vector<double> au(u.size()), mau(u.size());
    pb.a->apply(u, au);
    bd.apply(au, mau);
    double r = 0, nu = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      r += (mau[i] - lam * u[i]) * (mau[i] - lam * u[i]);
      nu += u[i] * u[i];
    }
    return std::sqrt(r / nu);
  }
};

TEST(ArnoldiRitz, FullKrylovSpaceGivesTheEigenvaluesOfMbdA) {
  Fixture f;
  const auto n = static_cast<int>(f.pb.a->rows());
  const RitzSpace rs = arnoldi_ritz(*f.pb.a, f.bd, f.b, *f.pb.domain, 0.0, n, {1e9, 0});
  const Eigen::VectorXd ev = f.dense_eigenvalues();
  ASSERT_EQ(rs.all_values.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(rs.all_values[static_cast<std::size_t>(i)], ev(i), 1e-8 * ev(n - 1));
  EXPECT_NEAR(rs.all_values.back(), ev(n - 1), 1e-8 * ev(n - 1));
  EXPECT_LT(ev(0), 0.2 * ev(n - 1));  // the problem does have small eigenvalues
}

TEST(ArnoldiRitz, KeepsRitzVectorsBelowTheThresholdWithHonestResiduals) {
  Fixture f;
  const Eigen::VectorXd ev = f.dense_eigenvalues();
  const double eps = 0.5 * (ev(2) + ev(3));  // keeps the three smallest
  const RitzSpace rs = arnoldi_ritz(*f.pb.a, f.bd, f.b, *f.pb.domain, 1e-10, 200, {eps, 0});
  ASSERT_EQ(rs.z.dim(), 3u);
  for (std::size_t j = 0; j < rs.z.dim(); ++j) {
    EXPECT_LT(rs.values[j], eps);
    EXPECT_NEAR(rs.values[j], ev(static_cast<Eigen::Index>(j)), 1e-6 * ev(static_cast<Eigen::Index>(j)));
    // The Arnoldi estimate |h_{m+1,m} e_mᵀ y| is the true residual of the unit Ritz vector.
    const double true_res = f.residual(rs.z.column(j), rs.values[j]);
    EXPECT_NEAR(true_res, rs.residuals[j], 1e-3 * true_res + 1e-9);
  }
  EXPECT_EQ(rs.a_products, static_cast<double>(rs.krylov_dim));
}

TEST(ArnoldiRitz, CapsTheDimension) {
  Fixture f;
  const RitzSpace rs = arnoldi_ritz(*f.pb.a, f.bd, f.b, *f.pb.domain, 1e-10, 200, {1e9, 4});
  EXPECT_EQ(rs.z.dim(), 4u);
}

TEST(LanczosRitz, PcgCoefficientsGiveTheExtremeEigenvaluesOfMbdA) {
  Fixture f;
  PcgOptions opt;
  opt.keep_lanczos_vectors = true;
  const auto res = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-12, 1000}, nullptr, opt);
  ASSERT_TRUE(res.converged());
  ASSERT_EQ(res.lanczos_vectors.size(), static_cast<std::size_t>(res.iterations));
  const Eigen::VectorXd ev = f.dense_eigenvalues();
  const RitzSpace rs = lanczos_ritz(res, *f.pb.domain, {0.5 * (ev(1) + ev(2)), 0});
  const double top = ev(ev.size() - 1);
  // The extreme Ritz values converge first (PCG stops at 1e-12 long after).
  EXPECT_NEAR(rs.all_values.front(), ev(0), 1e-8 * top);
  EXPECT_NEAR(rs.all_values.back(), top, 1e-8 * top);
  ASSERT_EQ(rs.z.dim(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_NEAR(rs.values[j], ev(static_cast<Eigen::Index>(j)), 1e-8 * top);
    EXPECT_LT(f.residual(rs.z.column(j), rs.values[j]), 1e-4 * top);
  }
}

TEST(LanczosRitz, DeflatingTheSmallestRitzVectorsCutsIterations) {
  Fixture f;
  PcgOptions opt;
  opt.keep_lanczos_vectors = true;
  const auto first = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-8, 1000}, nullptr, opt);
  const RitzSpace rs = lanczos_ritz(first, *f.pb.domain, {0.3, 0});
  ASSERT_GT(rs.z.dim(), 0u);
  const auto tl = TwoLevel::build(f.bd, rs.z, *f.pb.a, DeflationVariant::adef1);
  const auto b2 = test::random_vector(f.pb.a->rows(), 77);  // another right-hand side, same A
  const auto with_bd = pcg(*f.pb.a, f.bd, b2, *f.pb.domain, {1e-8, 1000});
  const auto with_tl = pcg(*f.pb.a, *tl, b2, *f.pb.domain, {1e-8, 1000});
  ASSERT_TRUE(with_tl.converged());
  EXPECT_LT(with_tl.iterations, with_bd.iterations);
}

// A PCG solve of f.b to tol, with its Lanczos vectors and products.
SolveResult lanczos_pcg(const Fixture& f, double tol) {
  PcgOptions opt;
  opt.keep_lanczos_vectors = true;
  opt.keep_lanczos_products = true;
  return pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {tol, 1000}, nullptr, opt);
}

// The same run long past convergence.
SolveResult long_pcg(const Fixture& f) { return lanczos_pcg(f, 1e-12); }

TEST(LanczosRayleighRitz, GivesTheSmallEigenpairsOfMbdAWithTrueResidualsAndProducts) {
  Fixture f;
  const auto res = long_pcg(f);
  ASSERT_TRUE(res.converged());
  const Eigen::VectorXd ev = f.dense_eigenvalues();
  const double top = ev(ev.size() - 1), eps = 0.5 * (ev(2) + ev(3));
  const RitzSpace rs = lanczos_rayleigh_ritz(res, f.bd, *f.pb.domain, {eps, 0});
  ASSERT_EQ(rs.z.dim(), 3u);
  ASSERT_TRUE(rs.has_az);
  const std::size_t n = f.pb.a->rows();
  std::vector<double> au(n);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(rs.values[j], ev(static_cast<Eigen::Index>(j)), 1e-8 * top);
    const std::vector<double> u = rs.z.column(j);
    EXPECT_NEAR(rs.residuals[j], f.residual(u, rs.values[j]), 1e-9 * top);
    // A Z_D from the kept products is A applied to Z_D.
    f.pb.a->apply(u, au);
    for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(rs.az[j * n + i], au[i], 1e-9 * top) << i;
  }
}

// Run to twice the unknowns (60), long past convergence, the Lanczos vectors
// have lost their orthogonality and T_m holds copies ("ghosts") of its
// converged Ritz values; Rayleigh–Ritz on
// the vectors' span holds each eigenvalue once, and no value outside M_BD A's
// spectrum.
TEST(LanczosRayleighRitz, HoldsEachConvergedEigenvalueOnceWhereTmHoldsGhosts) {
  Fixture f;
  PcgOptions opt;
  opt.keep_lanczos_vectors = true;
  opt.keep_lanczos_products = true;
  const auto n = static_cast<int>(f.pb.a->rows());
  const auto res = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-300, 2 * n}, nullptr, opt);
  const Eigen::VectorXd ev = f.dense_eigenvalues();
  const double top = ev(ev.size() - 1);
  auto copies_of_smallest = [&](const std::vector<double>& values) {
    return std::count_if(values.begin(), values.end(), [&](double v) { return std::abs(v - ev(0)) < 1e-8 * top; });
  };
  const RitzSpace tm = lanczos_ritz(res, *f.pb.domain, {1e9, 0});
  const RitzSpace rr = lanczos_rayleigh_ritz(res, f.bd, *f.pb.domain, {1e9, 0});
  ASSERT_GT(copies_of_smallest(tm.all_values), 1) << "no ghost: the test's premise does not hold";
  EXPECT_EQ(copies_of_smallest(rr.all_values), 1);
  EXPECT_LT(rr.all_values.size(), tm.all_values.size());  // the dependent directions are dropped
  EXPECT_GE(rr.all_values.front(), ev(0) - 1e-8 * top);
  EXPECT_LE(rr.all_values.back(), top + 1e-8 * top);
}

// A Monte-Carlo series' refinement (solver.refine_solves): a coarse space
// from a short solve, then a second right-hand side solved with it, whose
// search directions p come with their products A p exactly (keep_directions).
// Rayleigh–Ritz on span{Z, P} gives pairs at least as good as Z's own: by the
// minimax principle its smallest values are at most those of span{Z}, and the
// eigenvalues they approach come out closer; its A Z is A applied to Z.
TEST(RayleighRitz, OnACoarseSpaceAndALaterSolvesDirectionsRefinesItsPairs) {
  Fixture f;
  const auto first = lanczos_pcg(f, 1e-2);
  const Eigen::VectorXd ev = f.dense_eigenvalues();
  const double top = ev(ev.size() - 1), eps = 0.5 * (ev(2) + ev(3));
  RitzSpace z0 = lanczos_rayleigh_ritz(first, f.bd, *f.pb.domain, {eps, 0});
  ASSERT_GE(z0.z.dim(), 1u);
  const std::vector<double> before = z0.values;
  const std::size_t n = f.pb.a->rows(), r = z0.z.dim();
  std::vector<std::vector<double>> basis, products;
  for (std::size_t j = 0; j < r; ++j) {
    basis.push_back(z0.z.column(j));
    products.emplace_back(z0.az.begin() + static_cast<long>(j * n), z0.az.begin() + static_cast<long>((j + 1) * n));
  }
  auto tl = TwoLevel::build_with_products(f.bd, std::move(z0.z), std::move(z0.az), *f.pb.a, DeflationVariant::adef2);
  PcgOptions opt;
  opt.keep_directions = true;
  const auto second = pcg(*f.pb.a, *tl, test::random_vector(n, 9), *f.pb.domain, {1e-8, 1000}, nullptr, opt);
  ASSERT_TRUE(second.converged());
  ASSERT_EQ(second.directions.size(), static_cast<std::size_t>(second.iterations));
  std::vector<double> ap(n);
  for (std::size_t i = 0; i < second.directions.size(); ++i) {
    f.pb.a->apply(second.directions[i], ap);
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(second.direction_products[i][k], ap[k]) << i;
  }
  basis.insert(basis.end(), second.directions.begin(), second.directions.end());
  products.insert(products.end(), second.direction_products.begin(), second.direction_products.end());
  const RitzSpace refined = rayleigh_ritz(basis, products, f.bd, *f.pb.domain, {eps, 0});
  ASSERT_GE(refined.z.dim(), r);
  std::vector<double> au(n);
  for (std::size_t j = 0; j < r; ++j) {
    EXPECT_LE(refined.values[j], before[j] + 1e-12 * top) << j;
    EXPECT_LE(std::abs(refined.values[j] - ev(static_cast<Eigen::Index>(j))),
              std::abs(before[j] - ev(static_cast<Eigen::Index>(j))) + 1e-12 * top)
        << j;
    f.pb.a->apply(refined.z.column(j), au);
    for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(refined.az[j * n + i], au[i], 1e-9 * top) << i;
  }
  double error_before = 0, error_after = 0;
  for (std::size_t j = 0; j < r; ++j) {
    error_before += std::abs(before[j] - ev(static_cast<Eigen::Index>(j)));
    error_after += std::abs(refined.values[j] - ev(static_cast<Eigen::Index>(j)));
  }
  std::printf("Ritz value errors: %.3e from the first solve, %.3e refined (%zu pairs)\n", error_before, error_after, r);
  EXPECT_LT(error_after, 0.1 * error_before);  // not a vacuous refinement: the first solve's pairs were rough
  EXPECT_THROW(rayleigh_ritz(basis, {}, f.bd, *f.pb.domain, {eps, 0}), std::invalid_argument);
}

TEST(LanczosRayleighRitz, RefusesAResultWithoutLanczosProducts) {
  Fixture f;
  PcgOptions opt;
  opt.keep_lanczos_vectors = true;
  const auto res = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-6, 1000}, nullptr, opt);
  EXPECT_THROW(lanczos_rayleigh_ritz(res, f.bd, *f.pb.domain, {}), std::invalid_argument);
}

TEST(LanczosRitz, RefusesAResultWithoutLanczosVectors) {
  Fixture f;
  const auto res = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-6, 1000});
  EXPECT_THROW(lanczos_ritz(res, *f.pb.domain, {}), std::invalid_argument);
}

// The regenerated route forms from α, β and a second solve what lanczos_ritz
// forms from the kept vectors: the same pairs, the same Z_D and A Z_D to
// round-off (its sums run in blocks, combine's in rows), with the two solves
// agreeing bit for bit.
TEST(RegeneratedLanczosRitz, GivesTheSpaceOfTheKeptVectorsWithoutHoldingThem) {
  Fixture f;
  const auto kept = lanczos_pcg(f, 1e-8);
  const auto first = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-8, 1000});
  ASSERT_TRUE(first.converged());
  ASSERT_GT(first.iterations, static_cast<int>(RitzAccumulator::kBlock));  // at least one whole block
  RitzSelection select{0.3, 0, kResolvedRitzResidual};
  const RitzSpace want = lanczos_ritz(kept, *f.pb.domain, select);
  const RitzSpace got = regenerated_lanczos_ritz(first, *f.pb.a, f.bd, f.b, *f.pb.domain, select, true);
  EXPECT_EQ(got.regeneration_mismatch, 0.0);
  EXPECT_EQ(got.krylov_dim, want.krylov_dim);
  EXPECT_EQ(got.a_products, 2.0 * (first.iterations + 1));
  ASSERT_GT(want.z.dim(), 0u);
  ASSERT_EQ(got.z.dim(), want.z.dim());
  ASSERT_TRUE(got.has_az && want.has_az);
  EXPECT_EQ(got.values, want.values);
  EXPECT_EQ(got.residuals, want.residuals);
  const std::size_t n = f.pb.a->rows();
  for (std::size_t j = 0; j < got.z.dim(); ++j) {
    const std::vector<double> u = got.z.column(j), w = want.z.column(j);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_NEAR(u[i], w[i], 1e-12) << "column " << j << ", row " << i;
      ASSERT_NEAR(got.az[j * n + i], want.az[j * n + i], 1e-10 * (1 + std::abs(want.az[j * n + i])));
    }
  }
  // Without products: Z_D alone, and A Z_D left to the two-level set-up.
  const RitzSpace bare = regenerated_lanczos_ritz(first, *f.pb.a, f.bd, f.b, *f.pb.domain, select, false);
  EXPECT_FALSE(bare.has_az);
  EXPECT_TRUE(bare.az.empty());
  EXPECT_EQ(bare.z.dim(), want.z.dim());
}

TEST(RegeneratedLanczosRitz, SkipsTheSecondSolveWhenNoPairIsKept) {
  Fixture f;
  const auto first = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-8, 1000});
  const RitzSpace rs = regenerated_lanczos_ritz(first, *f.pb.a, f.bd, f.b, *f.pb.domain, {1e-12, 0}, true);
  EXPECT_EQ(rs.z.dim(), 0u);
  EXPECT_EQ(rs.a_products, first.iterations + 1.0);
  EXPECT_EQ(rs.all_values.size(), static_cast<std::size_t>(first.iterations));
}

TEST(RegeneratedLanczosRitz, RefusesASolveWithoutIterations) {
  Fixture f;
  SolveResult none;
  EXPECT_THROW(regenerated_lanczos_ritz(none, *f.pb.a, f.bd, f.b, *f.pb.domain, {}, true), std::invalid_argument);
}

}  // namespace
}  // namespace mm
