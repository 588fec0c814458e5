#include "solver/block_diagonal.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "tiny_problem.hpp"

namespace mm {
namespace {

// Pᵀ diag(N⁻¹) P, densely.
Eigen::MatrixXd dense_blocks(const test::TinyProblem& pb) {
  const Eigen::MatrixXd p = test::dense_pointing(*pb.pointing);
  const Eigen::MatrixXd n = test::dense_inverse_noise(*pb.noise);
  return p.transpose() * n.diagonal().asDiagonal() * p;
}

class BlockDiagonalInverse : public ::testing::TestWithParam<int> {};

TEST_P(BlockDiagonalInverse, InvertsPtDiagNinvP) {
  test::TinyProblem pb({400, 300}, 25, GetParam(), 16);
  const auto blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  const BlockDiagonal m = BlockDiagonal::from(blocks);
  const Eigen::MatrixXd d = dense_blocks(pb);
  const auto r = test::random_vector(m.rows(), 3);
  std::vector<double> z(m.rows());
  m.apply(r, z);
  const Eigen::VectorXd back = d * Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(back(static_cast<Eigen::Index>(i)), r[i], 1e-10);
  EXPECT_EQ(m.name(), "bd");
}

INSTANTIATE_TEST_SUITE_P(IAndIqu, BlockDiagonalInverse, ::testing::Values(1, 3));

TEST(PixelBlocks, CountsHits) {
  test::TinyProblem pb({400}, 25, 3, 8);
  const auto blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  double total = 0;
  for (double h : blocks.hits) total += h;
  EXPECT_DOUBLE_EQ(total, 400);
}

TEST(PixelBlocks, FlagsPixelsSeenAtTooFewAngles) {
  // Pixel 0 seen at 0° and 90° only: cos 2ψ = ±1, sin 2ψ = 0, U unconstrained.
  // Pixel 1 seen at 0°, 45°, 90°, 135°: well conditioned.
  const std::vector<int64_t> sky{0, 0, 1, 1, 1, 1};
  const double q = std::numbers::pi / 4;
  const std::vector<double> psi{0, 2 * q, 0, q, 2 * q, 3 * q};
  const Pointing p = Pointing::build(sky, psi, 3, 2);
  FftPlanCache plans;
  const InverseNoise n({0, 6}, {{2.0}}, plans);
  const auto blocks = PixelBlocks::accumulate(p, n);
  EXPECT_LT(blocks.rcond(0), 1e-12);
  EXPECT_GT(blocks.rcond(1), 0.4);
  const auto drop = ill_conditioned_pixels(blocks, 1e-3);
  EXPECT_EQ(drop, (std::vector<char>{1, 0}));
  EXPECT_THROW(BlockDiagonal::from(blocks), std::invalid_argument);
}

}  // namespace
}  // namespace mm
