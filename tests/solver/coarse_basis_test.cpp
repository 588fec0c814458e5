// A dense coarse space made orthonormal, nearly dependent directions dropped
// (solver/coarse_basis.hpp).
#include "solver/coarse_basis.hpp"

#include <gtest/gtest.h>

#include "solver/block_diagonal.hpp"
#include "solver/communicator.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

TEST(CoarseBasis, OrthonormalisesDropsANearCopyAndCarriesAZAlong) {
  const std::size_t n = 90;
  SerialCommunicator comm;
  std::vector<int64_t> pixels(n / 3);
  for (std::size_t p = 0; p < pixels.size(); ++p) pixels[p] = static_cast<int64_t>(p);
  const PixelDomain domain(pixels, 3, comm);
  auto a = test::random_vector(n, 1), b = test::random_vector(n, 2), noise = test::random_vector(n, 3);
  auto copy = a;  // a ghost: a's copy off by 1e-5 of its length (Gram eigenvalue ~1e-10, below 1e-6)
  for (std::size_t i = 0; i < n; ++i) copy[i] += 1e-5 * noise[i] / std::sqrt(static_cast<double>(n));
  CoarseSpace z = CoarseSpace::dense({a, b, copy}, n, 3);
  // A Z for a diagonal "A", to check that it is transformed with Z.
  auto diag = test::random_vector(n, 4);
  for (double& d : diag) d = 1 + d * d;
  std::vector<double> az;
  for (const auto* c : {&a, &b, &copy})
    for (std::size_t i = 0; i < n; ++i) az.push_back(diag[i] * (*c)[i]);
  EXPECT_EQ(orthonormalise(z, &az, domain), 1u);
  ASSERT_EQ(z.dim(), 2u);
  const Eigen::Map<const Eigen::MatrixXd> q(z.dense_values().data(), static_cast<Eigen::Index>(n), 2);
  EXPECT_LT((q.transpose() * q - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-13);
  // range(Z) still holds a and b.
  for (const auto* c : {&a, &b}) {
    const Eigen::VectorXd v = test::as_eigen(*c);
    EXPECT_LT((v - q * (q.transpose() * v)).norm(), 1e-5 * v.norm());
  }
  const Eigen::Map<const Eigen::MatrixXd> azm(az.data(), static_cast<Eigen::Index>(n), 2);
  EXPECT_LT((azm - test::as_eigen(diag).asDiagonal() * q).norm(), 1e-12 * azm.norm());
}

TEST(CoarseBasis, KeepsIndependentColumnsAndRefusesASparseSpace) {
  test::TinyProblem pb({300, 250}, 40, 3, 24);
  CoarseSpace z = CoarseSpace::dense({test::random_vector(120, 5), test::random_vector(120, 6)}, 120, 3);
  EXPECT_EQ(orthonormalise(z, nullptr, *pb.domain), 0u);
  EXPECT_EQ(z.dim(), 2u);
  CoarseSpace zs = CoarseSpace::a_priori(*pb.pointing, *pb.noise);
  EXPECT_THROW(orthonormalise(zs, nullptr, *pb.domain), std::invalid_argument);
}

Eigen::MatrixXd dense_columns(const CoarseSpace& z) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(z.rows()), static_cast<Eigen::Index>(z.dim()));
  for (std::size_t j = 0; j < z.dim(); ++j) m.col(static_cast<Eigen::Index>(j)) = test::as_eigen(z.column(j));
  return m;
}

TEST(BinnedAPriori, ColumnsAreMbdTimesTheWeightedBinnedOffsetOfEachGroupAndSumToTheMonopole) {
  test::TinyProblem pb({300, 250, 400, 350}, 40, 3, 24);
  const auto bd = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  const CoarseSpace z = CoarseSpace::a_priori_binned(*pb.pointing, *pb.noise, bd, 2);  // groups {0,1}, {2,3}
  ASSERT_EQ(z.dim(), 2u);
  EXPECT_FALSE(z.is_sparse());
  const Eigen::MatrixXd p = test::dense_pointing(*pb.pointing);
  const Eigen::VectorXd d = test::dense_inverse_noise(*pb.noise).diagonal();
  const Eigen::MatrixXd white = p.transpose() * d.asDiagonal() * p;  // M_BD⁻¹
  const Eigen::MatrixXd zd = dense_columns(z);
  for (Eigen::Index g = 0; g < 2; ++g) {
    Eigen::VectorXd offset = Eigen::VectorXd::Zero(p.rows());
    for (std::size_t j = 2 * static_cast<std::size_t>(g); j < 2 * static_cast<std::size_t>(g) + 2; ++j)
      for (std::size_t t = pb.noise->interval_begin(j); t < pb.noise->interval_end(j); ++t)
        offset(static_cast<Eigen::Index>(t)) = d(static_cast<Eigen::Index>(t));
    const Eigen::VectorXd want = white.ldlt().solve(p.transpose() * offset);
    EXPECT_LT((zd.col(g) - want).norm(), 1e-12 * want.norm()) << "group " << g;
  }
  // Pᵀ D 1 = M_BD⁻¹ 1_I, since P 1_I is the time stream of ones.
  const Eigen::VectorXd sum = zd.rowwise().sum();
  for (Eigen::Index i = 0; i < sum.size(); ++i) EXPECT_NEAR(sum(i), i % 3 == 0 ? 1.0 : 0.0, 1e-12) << "row " << i;
}

TEST(BinnedAPriori, TellsApartIntervalsThatSeeTheSamePixelsAtOtherAnglesWhereHitFractionsCannot) {
  // Two intervals sweeping the same 40 pixels in the same order (5 samples
  // each, 4 sweeps), at other polariser angles: the slow polariser's case.
  test::TinyProblem pb({800, 800}, 40, 3, 24, 1, 0, 11, 5);
  const auto bd = BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise));
  auto smallest_over_largest = [&](const CoarseSpace& z) {
    const Eigen::MatrixXd zd = dense_columns(z);
    const Eigen::VectorXd v = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(zd.transpose() * zd).eigenvalues();
    return v(0) / v(v.size() - 1);
  };
  EXPECT_LT(smallest_over_largest(CoarseSpace::a_priori(*pb.pointing, *pb.noise)), 1e-14);
  EXPECT_GT(smallest_over_largest(CoarseSpace::a_priori_binned(*pb.pointing, *pb.noise, bd)), 1e-6);
}

}  // namespace
}  // namespace mm
