// The deflation guard (A-DEF2's Zᵀ r = 0 held in finite precision), the coarse
// gain γ it and the storage rule rest on, and the automatic coarse storage
// (docs/two_level.md, "In finite precision").
#include "solver/deflation_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/coarse_gain.hpp"
#include "solver/pcg.hpp"
#include "two_level_problems.hpp"

namespace mm {
namespace {

using Fixture = test::FourIntervals;
using test::MonopoleProblem;

Eigen::MatrixXd dense_z(const CoarseSpace& z) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(z.rows()), static_cast<Eigen::Index>(z.dim()));
  for (std::size_t j = 0; j < z.dim(); ++j) m.col(static_cast<Eigen::Index>(j)) = test::as_eigen(z.column(j));
  return m;
}

CoarseSpace random_dense(std::size_t n, std::size_t r, unsigned seed) {
  std::vector<std::vector<double>> cols;
  for (std::size_t j = 0; j < r; ++j) cols.push_back(test::random_vector(n, seed + static_cast<unsigned>(j)));
  return CoarseSpace::dense(std::move(cols), n, 3);
}

std::vector<double> residual(const test::TinyProblem& pb, const std::vector<double>& b, const std::vector<double>& x) {
  std::vector<double> r(b.size());
  pb.a->apply(x, r);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = b[i] - r[i];
  return r;
}

TEST(BlockDiagonal, ApplyBlocksUndoesApply) {
  Fixture f;
  const auto x = test::random_vector(f.bd.rows(), 5);
  std::vector<double> y(x.size()), back(x.size());
  f.bd.apply(x, y);
  f.bd.apply_blocks(y, back);
  EXPECT_LT((test::as_eigen(back) - test::as_eigen(x)).norm(), 1e-12 * test::as_eigen(x).norm());
  // On a range of pixels: the same values as the whole-vector product.
  std::vector<double> part(9);
  f.bd.apply_blocks(std::span<const double>(y).subspan(12, 9), part, 4);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(part[i], back[12 + i]);
}

TEST(CoarseGain, IsTheLargestEigenvalueOfTheWhiteNoisePartOfAAgainstAOnRangeZ) {
  // γ = max yᵀ F y / yᵀ E y with F = Zᵀ Pᵀ diag(N⁻¹) P Z = Zᵀ M_BD⁻¹ Z, from the dense twins.
  Fixture f;
  const Eigen::MatrixXd p = test::dense_pointing(*f.pb.pointing);
  const Eigen::MatrixXd ninv = test::dense_inverse_noise(*f.pb.noise);
  const Eigen::MatrixXd white = p.transpose() * Eigen::MatrixXd(ninv.diagonal().asDiagonal()) * p;
  const Eigen::MatrixXd a = f.pb.dense_a();
  for (const CoarseSpace& z : {CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), random_dense(f.bd.rows(), 5, 7)}) {
    const Eigen::MatrixXd zd = dense_z(z);
    const Eigen::MatrixXd fd = zd.transpose() * white * zd, ed = zd.transpose() * a * zd;
    EXPECT_LT((block_gram_local(z, f.bd, *f.pb.domain) - fd).norm(), 1e-10 * fd.norm());
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> gen(fd, ed);
    const double expected = gen.eigenvalues().maxCoeff();
    EXPECT_NEAR(coarse_gain(ed, fd), expected, 1e-9 * expected) << (z.is_sparse() ? "Z_S" : "dense Z");
  }
}

TEST(CoarseGain, IsLargeForTheNearNullMonopole) {
  MonopoleProblem f;
  const auto tl = TwoLevel::build(f.bd, f.z, *f.pb.a, DeflationVariant::adef2);
  // 1ᵀ M_BD⁻¹ 1 / 1ᵀ A 1: the white-noise weight of the monopole over what 1/f noise leaves of it.
  EXPECT_GT(tl->setup().coarse_gain, 100.0);
}

TEST(DeflationGuard, DriftIsTheNormOfTheProjectionOntoRangeZOverTheNormOfR) {
  Fixture f;
  const auto c = random_dense(f.bd.rows(), 1, 40).column(0);
  // Z_S, a dense Z, and one with a repeated column (G = Zᵀ Z singular: its pseudo-inverse).
  for (const CoarseSpace& z : {CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), random_dense(f.bd.rows(), 3, 9),
                               CoarseSpace::dense({c, c}, c.size(), 3)}) {
    const auto tl = TwoLevel::build(f.bd, z, *f.pb.a, DeflationVariant::adef2);
    const DeflationGuard guard(*tl, *f.pb.a);
    const auto r = test::random_vector(z.rows(), 12);
    const Eigen::MatrixXd zd = dense_z(z);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(zd);
    const Eigen::MatrixXd q = Eigen::MatrixXd(qr.householderQ()).leftCols(qr.rank());
    const double expected = (q.transpose() * test::as_eigen(r)).norm() / test::as_eigen(r).norm();
    EXPECT_NEAR(guard.drift(r), expected, 1e-12) << "dim Z " << z.dim();
  }
}

TEST(DeflationGuard, RestoringZeroesZtrKeepsRTheResidualOfXAndTakesZOutOfTheDirection) {
  Fixture f;
  const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a,
                                  DeflationVariant::adef2, CoarseStorage::float64);
  const DeflationGuard guard(*tl, *f.pb.a);
  const auto b = test::random_vector(f.bd.rows(), 1);
  auto x = test::random_vector(f.bd.rows(), 2), p = test::random_vector(f.bd.rows(), 3);
  auto r = residual(f.pb, b, x);
  std::vector<double> ap(p.size());
  f.pb.a->apply(p, ap);
  ASSERT_GT(guard.drift(r), 0.01);
  const ResidualInvariant::Direction last{p, ap};
  const double left = guard.restore(x, r, &last);
  EXPECT_LT(left, 1e-13);
  EXPECT_EQ(guard.drift(r), left);
  const auto true_r = residual(f.pb, b, x);
  EXPECT_LT((test::as_eigen(r) - test::as_eigen(true_r)).norm(), 1e-12 * test::as_eigen(b).norm());
  // Zᵀ A p = 0 for the corrected direction.
  f.pb.a->apply(p, ap);
  std::vector<double> ztap(tl->coarse_space().dim());
  tl->coarse_space().apply_transpose_local(ap, *f.pb.domain, ztap);
  EXPECT_LT(test::as_eigen(ztap).norm(), 1e-12 * test::as_eigen(ap).norm());
}

TEST(DeflationGuard, OnlyAdef2KeepsTheInvariant) {
  Fixture f;
  const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a,
                                  DeflationVariant::adef1);
  EXPECT_THROW(DeflationGuard(*tl, *f.pb.a), std::invalid_argument);
}

TEST(DeflationGuard, HoldsTheDriftBelowItsThresholdInEveryIterationAndTheSameCountForEitherStorage) {
  MonopoleProblem f;
  const auto bd = pcg(*f.pb.a, f.bd, f.b, *f.pb.domain, {1e-8, 5000});
  ASSERT_TRUE(bd.converged());
  std::vector<int> counts;
  for (auto storage : {CoarseStorage::float32, CoarseStorage::float64}) {
    const auto tl = TwoLevel::build(f.bd, f.z, *f.pb.a, DeflationVariant::adef2, storage);
    const DeflationGuard guard(*tl, *f.pb.a);
    const auto x0 = tl->deflated_start(f.b);
    PcgOptions o;
    o.x0 = x0;
    o.invariant = &guard;
    const auto res = pcg(*f.pb.a, *tl, f.b, *f.pb.domain, {1e-8, 5000}, nullptr, o);
    ASSERT_TRUE(res.converged()) << to_string(storage);
    ASSERT_EQ(res.invariant_drift.size(), res.rel_residual.size());
    for (std::size_t i = 0; i < res.invariant_drift.size(); ++i)
      ASSERT_LE(res.invariant_drift[i], DeflationGuard::kThreshold) << to_string(storage) << " iteration " << i;
    EXPECT_LE(res.iterations, 1.1 * bd.iterations) << to_string(storage) << ": M_BD " << bd.iterations;
    EXPECT_LT(res.true_rel_residual, 2e-8) << to_string(storage);
    counts.push_back(res.iterations);
  }
  EXPECT_LE(std::abs(counts[0] - counts[1]), std::max(1, counts[1] / 20)) << counts[0] << " against " << counts[1];
}

// A with an error along a fixed direction that range(Z) sees, of relative size
// eps in every product: a stand-in for the rounding that makes Zᵀ r drift (on
// this small problem the rounding itself leaves the drift below 1e-8, and an
// error of 1e-7 a product leaves it at about 3.5e-8 unguarded; the geometric
// growth of the seed-4 grid is checked by TwoLevelNeverLosesToMbd.grid_intensity_seed4).
class PerturbedProduct final : public LinearOperator {
 public:
  PerturbedProduct(const LinearOperator& a, std::vector<double> w, double eps) : a_(&a), w_(std::move(w)), eps_(eps) {}
  std::size_t rows() const override { return a_->rows(); }
  std::size_t cols() const override { return a_->cols(); }

 private:
  void apply_impl(std::span<const double> x, std::span<double> y) const override {
    a_->apply(x, y);
    double yy = 0;
    for (double v : y) yy += v * v;
    const double scale = eps_ * std::sqrt(yy);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += scale * w_[i];
  }
  const LinearOperator* a_;
  std::vector<double> w_;  // unit norm
  double eps_;
};

TEST(DeflationGuard, HoldsTheDriftOfAPerturbedProductBelowItsThresholdWhereUnguardedItGrows) {
  MonopoleProblem f;
  auto w = test::random_vector(f.bd.rows(), 77);
  const double norm = test::as_eigen(w).norm();
  for (double& v : w) v /= norm;
  const PerturbedProduct a(*f.pb.a, w, 1e-7);
  const auto tl = TwoLevel::build(f.bd, f.z, *f.pb.a, DeflationVariant::adef2, CoarseStorage::float64);
  const DeflationGuard guard(*tl, *f.pb.a);
  // The guard's drift, never restored: what PCG would see without it.
  struct MeasureOnly final : ResidualInvariant {
    const DeflationGuard* guard = nullptr;
    double drift(std::span<const double> r) const override { return guard->drift(r); }
    double threshold() const override { return std::numeric_limits<double>::infinity(); }
    double restore(std::span<double>, std::span<double>, const Direction*) const override { return 0; }
  } measure;
  measure.guard = &guard;
  const auto x0 = tl->deflated_start(f.b);
  auto solve = [&](const ResidualInvariant& inv) {
    PcgOptions o;
    o.x0 = x0;
    o.invariant = &inv;
    return pcg(a, *tl, f.b, *f.pb.domain, {1e-8, 5000}, nullptr, o);
  };
  const auto unguarded = solve(measure), guarded = solve(guard);
  EXPECT_EQ(unguarded.restorations, 0);
  EXPECT_GT(*std::max_element(unguarded.invariant_drift.begin(), unguarded.invariant_drift.end()),
            DeflationGuard::kThreshold);
  ASSERT_TRUE(guarded.converged());
  EXPECT_GT(guarded.restorations, 0);
  for (std::size_t i = 0; i < guarded.invariant_drift.size(); ++i)
    ASSERT_LE(guarded.invariant_drift[i], DeflationGuard::kThreshold) << "iteration " << i;
  const auto bd = pcg(a, f.bd, f.b, *f.pb.domain, {1e-8, 5000});
  ASSERT_TRUE(bd.converged());
  EXPECT_LE(guarded.iterations, 1.1 * bd.iterations) << "M_BD " << bd.iterations;
}

TEST(TwoLevelStorage, AutomaticTakesFloat64ForOneColumnAndForAdef2AndFloat32ForAWellConditionedAdef1) {
  Fixture f;
  const auto one = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise, 1), *f.pb.a,
                                   DeflationVariant::adef1);
  EXPECT_EQ(one->storage(), CoarseStorage::float64);
  EXPECT_EQ(one->setup().storage_reason, "dim Z 1 < 8");
  // Eight random columns: γ is small, so u γ √8 is well below A-DEF1's 1e-4, never below A-DEF2's 1e-8.
  const auto z = random_dense(f.bd.rows(), 8, 30);
  const auto adef1 = TwoLevel::build(f.bd, z, *f.pb.a, DeflationVariant::adef1);
  EXPECT_EQ(adef1->storage(), CoarseStorage::float32) << adef1->setup().storage_reason;
  const auto adef2 = TwoLevel::build(f.bd, z, *f.pb.a, DeflationVariant::adef2);
  EXPECT_EQ(adef2->storage(), CoarseStorage::float64) << adef2->setup().storage_reason;
  const auto asked = TwoLevel::build(f.bd, z, *f.pb.a, DeflationVariant::adef2, CoarseStorage::float32);
  EXPECT_EQ(asked->storage(), CoarseStorage::float32);
  EXPECT_EQ(asked->setup().storage_reason, "asked for");
  EXPECT_EQ(coarse_storage_from_string("auto"), CoarseStorage::automatic);
  EXPECT_THROW(coarse_storage_from_string("half"), std::invalid_argument);
}

}  // namespace
}  // namespace mm
