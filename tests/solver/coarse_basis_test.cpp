// A dense coarse space made orthonormal, nearly dependent directions dropped
// (solver/coarse_basis.hpp).
#include "solver/coarse_basis.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mm
