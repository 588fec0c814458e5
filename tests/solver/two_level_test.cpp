#include "solver/two_level.hpp"

#include <gtest/gtest.h>

#include "solver/pcg.hpp"
#include "solver/ritz.hpp"
#include "two_level_problems.hpp"

namespace mm {
namespace {

// A problem with several intervals, so that Z_S has several columns.
using Fixture = test::FourIntervals;

Eigen::MatrixXd dense_z(const CoarseSpace& z) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(z.rows()), static_cast<Eigen::Index>(z.dim()));
  for (std::size_t j = 0; j < z.dim(); ++j) m.col(static_cast<Eigen::Index>(j)) = test::as_eigen(z.column(j));
  return m;
}

Eigen::MatrixXd dense_of(const LinearOperator& op) {
  const auto n = static_cast<Eigen::Index>(op.cols());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(op.rows()), n);
  std::vector<double> e(op.cols()), y(op.rows());
  for (Eigen::Index j = 0; j < n; ++j) {
    std::fill(e.begin(), e.end(), 0.0);
    e[static_cast<std::size_t>(j)] = 1;
    op.apply(e, y);
    m.col(j) = test::as_eigen(y);
  }
  return m;
}

TEST(CoarseSpaceAPriori, RowsOfTheIntensityPartSumToOneAndPolarisationRowsAreZero) {
  Fixture f;
  for (std::size_t rank : {0u, 2u, 1u}) {
    const auto z = CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise, rank);
    EXPECT_EQ(z.dim(), rank ? rank : 4u);
    const Eigen::MatrixXd d = dense_z(z);
    for (Eigen::Index p = 0; p < d.rows() / 3; ++p) {
      EXPECT_NEAR(d.row(3 * p).sum(), 1.0, 1e-14) << "pixel " << p << " rank " << rank;
      EXPECT_EQ(d.row(3 * p + 1).norm(), 0.0);
      EXPECT_EQ(d.row(3 * p + 2).norm(), 0.0);
    }
  }
}

TEST(CoarseSpaceAPriori, EntriesAreHitFractionsPerIntervalGroup) {
  Fixture f;
  const auto z = CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise, 2);  // groups {0,1}, {2,3}
  EXPECT_EQ(z.group_of_interval(), (std::vector<std::size_t>{0, 0, 1, 1}));
  const auto pix = f.pb.pointing->pixel_index();
  std::vector<double> hits0(f.pb.pointing->n_pixels()), hits(f.pb.pointing->n_pixels());
  for (std::size_t t = 0; t < pix.size(); ++t) {
    hits[static_cast<std::size_t>(pix[t])] += 1;
    if (t < f.pb.noise->interval_end(1)) hits0[static_cast<std::size_t>(pix[t])] += 1;
  }
  const auto col0 = z.column(0);
  for (std::size_t p = 0; p < hits.size(); ++p) EXPECT_NEAR(col0[3 * p], hits0[p] / hits[p], 1e-15);
}

TEST(CoarseSpaceAPriori, RankOneIsTheVectorOfOnesInIntensity) {
  Fixture f;
  const auto col = CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise, 1).column(0);
  for (std::size_t i = 0; i < col.size(); ++i) EXPECT_DOUBLE_EQ(col[i], i % 3 == 0 ? 1.0 : 0.0);
}

TEST(CoarseSpace, TransposeIsTheAdjointOfApply) {
  Fixture f;
  const auto z = CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise);
  const auto e = test::random_vector(z.dim(), 1), v = test::random_vector(z.rows(), 2);
  std::vector<double> ze(z.rows()), ztv(z.dim());
  z.apply(e, ze);
  z.apply_transpose_local(v, *f.pb.domain, ztv);
  double a = 0, b = 0;
  for (std::size_t i = 0; i < v.size(); ++i) a += ze[i] * v[i];
  for (std::size_t j = 0; j < e.size(); ++j) b += e[j] * ztv[j];
  EXPECT_NEAR(a, b, 1e-12 * std::abs(a));
}

// The identities hold to round-off with the float64 storage, and to the
// float32 rounding of C and Z (relative 6e-8, with margin) with the default one.
class TwoLevelStorage : public ::testing::TestWithParam<CoarseStorage> {
 protected:
  double tol(double float64_tol) const { return GetParam() == CoarseStorage::float64 ? float64_tol : 1e-6; }
};
INSTANTIATE_TEST_SUITE_P(Float64AndFloat32, TwoLevelStorage,
                         ::testing::Values(CoarseStorage::float64, CoarseStorage::float32),
                         [](const auto& p) { return to_string(p.param); });

TEST_P(TwoLevelStorage, CorrectionColumnsAreZMinusMbdTimesTheFullProductOfEachColumn) {
  // The sparse A Z multiplies only the intervals that see a column's pixels;
  // C = Z − M_BD A Z built from it must equal the one from full products.
  Fixture f;
  const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a,
                                  DeflationVariant::adef1, GetParam());
  for (std::size_t j = 0; j < tl->coarse_space().dim(); ++j) {
    const auto col = tl->coarse_space().column(j);
    std::vector<double> az(col.size()), mbd_az(col.size());
    f.pb.a->apply(col, az);
    f.bd.apply(az, mbd_az);
    const auto got = tl->correction_column(j);
    for (std::size_t i = 0; i < az.size(); ++i)
      ASSERT_NEAR(got[i], col[i] - mbd_az[i], tol(1e-12) * (test::as_eigen(mbd_az).norm() + 1)) << "column " << j;
  }
  // Random pixels are seen by every interval here, so no product is saved.
  EXPECT_NEAR(tl->setup().az_a_products, 4.0, 1e-12);
}

TEST(TwoLevel, CoarseMatrixIsSymmetricPositiveDefinite) {
  Fixture f;
  const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a,
                                  DeflationVariant::adef1);
  const Eigen::MatrixXd& e = tl->coarse_matrix();
  const Eigen::MatrixXd z = dense_z(tl->coarse_space());
  const Eigen::MatrixXd want = z.transpose() * f.pb.dense_a() * z;
  EXPECT_LT((e - want).norm(), 1e-10 * want.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(e).eigenvalues().minCoeff(), 0.0);
}

TEST_P(TwoLevelStorage, Adef1MapsAZOntoZ) {
  Fixture f;
  const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a,
                                  DeflationVariant::adef1, GetParam());
  for (std::size_t j = 0; j < tl->coarse_space().dim(); ++j) {
    const auto zj = tl->coarse_space().column(j);
    std::vector<double> azj(zj.size()), mazj(zj.size());
    f.pb.a->apply(zj, azj);
    tl->apply(azj, mazj);
    for (std::size_t i = 0; i < zj.size(); ++i) ASSERT_NEAR(mazj[i], zj[i], tol(1e-10)) << "column " << j;
  }
}

TEST(TwoLevel, Adef1ActsLikeMbdOnVectorsAOrthogonalToZ) {
  Fixture f;
  const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a,
                                  DeflationVariant::adef1);
  // y = x − Z E⁻¹ Zᵀ A x is A-orthogonal to Z.
  const Eigen::MatrixXd a = f.pb.dense_a(), z = dense_z(tl->coarse_space());
  const Eigen::VectorXd x = test::as_eigen(test::random_vector(a.rows(), 8));
  const Eigen::VectorXd y = x - z * tl->coarse_matrix().ldlt().solve(z.transpose() * a * x);
  ASSERT_LT((z.transpose() * a * y).norm(), 1e-8 * (z.transpose() * a * x).norm());
  std::vector<double> ayv(static_cast<std::size_t>(a.rows())), m2(ayv.size()), mbd(ayv.size());
  Eigen::Map<Eigen::VectorXd>(ayv.data(), a.rows()) = a * y;
  tl->apply(ayv, m2);
  f.bd.apply(ayv, mbd);
  for (std::size_t i = 0; i < m2.size(); ++i) EXPECT_NEAR(m2[i], mbd[i], 1e-9 * test::as_eigen(mbd).norm());
}

// The dense formulas of paper eq. 2 (A-DEF1) and appendix B (A-DEF2).
Eigen::MatrixXd two_level_formula(const Eigen::MatrixXd& a, const Eigen::MatrixXd& mbd, const Eigen::MatrixXd& z,
                                  DeflationVariant v) {
  const Eigen::MatrixXd einv = (z.transpose() * a * z).inverse();
  const Eigen::MatrixXd i = Eigen::MatrixXd::Identity(a.rows(), a.cols());
  if (v == DeflationVariant::adef1) return mbd * (i - a * z * einv * z.transpose()) + z * einv * z.transpose();
  return (i - z * einv * z.transpose() * a) * mbd + z * einv * z.transpose();
}

TEST_P(TwoLevelStorage, BothVariantsMatchTheirDenseFormulasForSparseAndDenseCoarseSpaces) {
  // Dense (Ritz-like) columns: under float32 both Z and C are stored rounded;
  // the sparse Z_S keeps Z exact and rounds only C.
  Fixture f;
  const Eigen::MatrixXd a = f.pb.dense_a(), mbd = dense_of(f.bd);
  std::vector<std::vector<double>> cols;
  for (unsigned k = 0; k < 5; ++k) cols.push_back(test::random_vector(a.rows(), 40 + k));
  for (const bool sparse : {true, false})
    for (auto v : {DeflationVariant::adef1, DeflationVariant::adef2}) {
      auto z = sparse ? CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise, 3) : CoarseSpace::dense(cols, cols[0].size(), 3);
      const auto tl = TwoLevel::build(f.bd, std::move(z), *f.pb.a, v, GetParam());
      const Eigen::MatrixXd want = two_level_formula(a, mbd, dense_z(tl->coarse_space()), v);
      EXPECT_LT((dense_of(*tl) - want).norm(), tol(1e-9) * want.norm()) << to_string(v) << (sparse ? " Z_S" : " dense Z");
    }
}

TEST(TwoLevel, Float32StorageSolvesToTheSameMapAsFloat64To1e10) {
  // The precision trade of issue 6: the stored C and Z are rounded, the
  // system is not, so a tight solve lands on the same map. Both coarse spaces,
  // both variants.
  Fixture f;
  const auto b = test::random_vector(f.pb.a->rows(), 31);
  std::vector<std::vector<double>> cols;
  for (unsigned k = 0; k < 3; ++k) cols.push_back(test::random_vector(f.pb.a->rows(), 50 + k));
  for (const bool sparse : {true, false})
    for (auto v : {DeflationVariant::adef1, DeflationVariant::adef2}) {
      auto z = [&] { return sparse ? CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise) : CoarseSpace::dense(cols, cols[0].size(), 3); };
      const auto exact = TwoLevel::build(f.bd, z(), *f.pb.a, v, CoarseStorage::float64);
      const auto rounded = TwoLevel::build(f.bd, z(), *f.pb.a, v, CoarseStorage::float32);
      const auto x64 = pcg(*f.pb.a, *exact, b, *f.pb.domain, {1e-14, 2000});
      const auto x32 = pcg(*f.pb.a, *rounded, b, *f.pb.domain, {1e-14, 2000});
      ASSERT_TRUE(x64.converged() && x32.converged()) << to_string(v) << (sparse ? " Z_S" : " dense Z");
      EXPECT_LE(std::abs(x32.iterations - x64.iterations), 1) << to_string(v) << (sparse ? " Z_S" : " dense Z");
      const double diff = (test::as_eigen(x32.x) - test::as_eigen(x64.x)).norm() / test::as_eigen(x64.x).norm();
      EXPECT_LT(diff, 1e-10) << to_string(v) << (sparse ? " Z_S" : " dense Z");
    }
}

TEST(TwoLevel, PcgReachesTheSameMapAsWithMbd) {
  Fixture f;
  const auto b = test::random_vector(f.pb.a->rows(), 21);
  const auto ref = pcg(*f.pb.a, f.bd, b, *f.pb.domain, {1e-11, 2000});
  ASSERT_TRUE(ref.converged());
  for (auto v : {DeflationVariant::adef1, DeflationVariant::adef2}) {
    const auto tl = TwoLevel::build(f.bd, CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise), *f.pb.a, v);
    const auto res = pcg(*f.pb.a, *tl, b, *f.pb.domain, {1e-11, 2000});
    ASSERT_TRUE(res.converged()) << to_string(v);
    EXPECT_LT((test::as_eigen(res.x) - test::as_eigen(ref.x)).norm(), 1e-8 * test::as_eigen(ref.x).norm());
  }
}

TEST(TwoLevel, ADependentCoarseSpaceDeflatesLikeItsIndependentColumns) {
  // Repeated scans of one circle give identical a priori columns: E is then
  // singular and its pseudo-inverse must give the preconditioner of Z = [c].
  Fixture f;
  const auto c = CoarseSpace::a_priori(*f.pb.pointing, *f.pb.noise, 1).column(0);
  const std::vector<double> cv(c.begin(), c.end());
  const auto r = test::random_vector(f.pb.a->rows(), 5);
  for (auto v : {DeflationVariant::adef1, DeflationVariant::adef2}) {
    const auto twice = TwoLevel::build(f.bd, CoarseSpace::dense({cv, cv}, cv.size(), 3), *f.pb.a, v);
    const auto once = TwoLevel::build(f.bd, CoarseSpace::dense({cv}, cv.size(), 3), *f.pb.a, v);
    EXPECT_EQ(twice->setup().e_rank, 1);
    EXPECT_EQ(once->setup().e_rank, 1);
    std::vector<double> y2(r.size()), y1(r.size());
    twice->apply(r, y2);
    once->apply(r, y1);
    EXPECT_LT((test::as_eigen(y2) - test::as_eigen(y1)).norm(), 1e-10 * test::as_eigen(y1).norm()) << to_string(v);
  }
}

TEST(TwoLevel, RejectsANullCoarseSpace) {
  Fixture f;
  const std::vector<double> zero(f.pb.a->rows(), 0.0);
  EXPECT_THROW(TwoLevel::build(f.bd, CoarseSpace::dense({zero}, zero.size(), 3), *f.pb.a, DeflationVariant::adef1),
               std::runtime_error);
}

}  // namespace
}  // namespace mm
