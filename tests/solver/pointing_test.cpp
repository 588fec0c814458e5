#include "solver/pointing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

#include "same_pointing.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

class PointingAdjoint : public ::testing::TestWithParam<int> {};

TEST_P(PointingAdjoint, SatisfiesPxDotYEqualsXDotPtY) {
  const int ns = GetParam();
  const auto d = test::tiny_data({300}, 40, 1);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, ns, d.n_sky);
  const auto x = test::random_vector(p.cols(), 2), y = test::random_vector(p.rows(), 3);
  std::vector<double> px(p.rows()), pty(p.cols());
  p.apply(x, px);
  p.apply_transpose(y, pty);
  EXPECT_NEAR(dot(px, y), dot(x, pty), 1e-12 * std::sqrt(dot(px, px) * dot(y, y)));
}

TEST_P(PointingAdjoint, MatchesTheDenseMatrix) {
  const int ns = GetParam();
  const auto d = test::tiny_data({120}, 25, 4);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, ns, d.n_sky);
  const Eigen::MatrixXd dense = test::dense_pointing(p);
  // Rows of the dense twin are built from the stored weights: check them against ψ.
  for (std::size_t t = 0; t < p.rows(); ++t) {
    const auto r = static_cast<Eigen::Index>(t);
    EXPECT_DOUBLE_EQ(dense.row(r).sum(), ns == 1 ? 1.0 : 1 + std::cos(2 * d.psi[t]) + std::sin(2 * d.psi[t]));
  }
  const auto x = test::random_vector(p.cols(), 5);
  std::vector<double> px(p.rows());
  p.apply(x, px);
  const Eigen::VectorXd want = dense * test::as_eigen(x);
  for (std::size_t t = 0; t < p.rows(); ++t) EXPECT_NEAR(px[t], want(static_cast<Eigen::Index>(t)), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(IAndIqu, PointingAdjoint, ::testing::Values(1, 3));

TEST(Pointing, CompressesToObservedPixelsInAscendingOrder) {
  const std::vector<int64_t> sky{9, 3, 3, 7, 9};
  const std::vector<double> psi(5, 0.0);
  const Pointing p = Pointing::build(sky, psi, 1, 12);
  EXPECT_EQ(p.sky_pixels(), (std::vector<int64_t>{3, 7, 9}));
  const std::vector<int32_t> want{2, 0, 0, 1, 2};
  EXPECT_TRUE(std::equal(want.begin(), want.end(), p.pixel_index().begin()));
}

TEST(Pointing, RejectsPixelsOutsideTheMap) {
  const std::vector<int64_t> sky{0, 12};
  const std::vector<double> psi(2, 0.0);
  EXPECT_THROW(Pointing::build(sky, psi, 1, 12), std::invalid_argument);
  EXPECT_THROW(Pointing::build(sky, std::vector<double>(1), 3, 13), std::invalid_argument);
}

TEST(Pointing, RemovedPixelsGetZeroRowsAndTheRestAreRenumbered) {
  const std::vector<int64_t> sky{1, 2, 3, 2};
  const std::vector<double> psi(4, 0.0);
  Pointing p = Pointing::build(sky, psi, 1, 4);
  const std::vector<char> drop{0, 1, 0};  // drop sky pixel 2
  p.remove_pixels(drop);
  EXPECT_EQ(p.sky_pixels(), (std::vector<int64_t>{1, 3}));
  const std::vector<double> x{10, 30};
  std::vector<double> tod(4);
  p.apply(x, tod);
  EXPECT_EQ(tod, (std::vector<double>{10, 0, 30, 0}));
}

// Angles on the simulated schedules' 45° steps: 4 distinct weight pairs.
test::TinyData stepped_data(std::size_t n, int64_t n_sky, unsigned seed) {
  auto d = test::tiny_data({n}, n_sky, seed, 3);
  for (std::size_t t = 0; t < d.psi.size(); ++t) d.psi[t] = std::numbers::pi / 4 * static_cast<double>((t / 2) % 4);
  return d;
}

TEST(PointingWeights, FewDistinctPairsAreTabledAtOneBytePerSample) {
  const auto d = stepped_data(200, 30, 7);
  const Pointing tabled = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  const Pointing dense = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky, WeightStorage::dense);
  ASSERT_TRUE(tabled.weights_in_table());
  EXPECT_EQ(tabled.weight_pairs(), 4u);
  EXPECT_DOUBLE_EQ(tabled.bytes_per_sample(), 5.0);
  EXPECT_FALSE(dense.weights_in_table());
  EXPECT_DOUBLE_EQ(dense.bytes_per_sample(), 20.0);
  for (std::size_t t = 0; t < d.psi.size(); ++t) {
    EXPECT_EQ(tabled.qu_weight(t)[0], std::cos(2 * d.psi[t]));
    EXPECT_EQ(tabled.qu_weight(t)[1], std::sin(2 * d.psi[t]));
  }
}

// build() tables the pairs from the angles without the dense weights: the
// result must be the pointing from_weights() makes of those weights, table,
// indices and all, whether the angles come in runs or alternate.
TEST(PointingWeights, TablingFromTheAnglesGivesTheTableOfTheDenseWeights) {
  auto d = stepped_data(240, 30, 13);
  for (std::size_t t = 200; t < 240; ++t) d.psi[t] = std::numbers::pi / 4 * static_cast<double>(t % 3);  // no runs
  const Pointing from_angles = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  const Pointing from_weights = Pointing::from_weights(d.sky_pixel, Pointing::polariser_weights(d.psi), 3, d.n_sky);
  ASSERT_TRUE(from_angles.weights_in_table());
  ASSERT_TRUE(from_weights.weights_in_table());
  EXPECT_EQ(from_angles.weight_pairs(), from_weights.weight_pairs());
  EXPECT_DOUBLE_EQ(from_angles.bytes_per_sample(), 5.0);
  EXPECT_EQ(from_angles.sky_pixels(), from_weights.sky_pixels());
  for (std::size_t t = 0; t < d.psi.size(); ++t) {
    ASSERT_EQ(from_angles.pixel_index()[t], from_weights.pixel_index()[t]) << "sample " << t;
    ASSERT_EQ(from_angles.qu_weight(t), from_weights.qu_weight(t)) << "sample " << t;
  }
  EXPECT_TRUE(test::dense_pointing(from_angles).isApprox(test::dense_pointing(from_weights), 0.0));
}

TEST(PointingWeights, TabledAndDenseProductsAreBitForBitEqualOnEverySampleRange) {
  const auto d = stepped_data(300, 40, 8);
  const Pointing tabled = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  const Pointing dense = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky, WeightStorage::dense);
  ASSERT_TRUE(tabled.weights_in_table());
  // The products A·x makes: windows that start and end inside runs of a pixel.
  test::expect_same_products_on_every_window(tabled, dense);
  EXPECT_TRUE(test::dense_pointing(tabled).isApprox(test::dense_pointing(dense), 0.0));
}

TEST(PointingWeights, TheDenseCopyOfATableHoldsTheSameWeights) {
  const auto d = stepped_data(120, 20, 11);
  const Pointing tabled = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  const Pointing copy = tabled.with_dense_weights();
  EXPECT_FALSE(copy.weights_in_table());
  for (std::size_t t = 0; t < d.psi.size(); ++t) EXPECT_EQ(copy.qu_weight(t), tabled.qu_weight(t));
}

TEST(PointingWeights, MoreThan256DistinctPairsStayDense) {
  // Exactly the table's capacity is tabled; one more pair is not.
  for (const std::size_t pairs : {Pointing::kMaxWeightPairs, Pointing::kMaxWeightPairs + 1}) {
    std::vector<int64_t> sky(2 * pairs);
    std::vector<double> psi(2 * pairs);
    for (std::size_t t = 0; t < sky.size(); ++t) {
      sky[t] = static_cast<int64_t>(t % 5);
      psi[t] = 0.01 * static_cast<double>(t % pairs);
    }
    const Pointing p = Pointing::build(sky, psi, 3, 5);
    EXPECT_EQ(p.weights_in_table(), pairs <= Pointing::kMaxWeightPairs) << pairs << " pairs";
    if (p.weights_in_table()) {
      EXPECT_EQ(p.weight_pairs(), pairs);
    }
  }
  const auto d = test::tiny_data({400}, 20, 12);  // continuous random angles
  EXPECT_FALSE(Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky).weights_in_table());
}

TEST(PointingWeights, NoSamplesLeaveAnEmptyDensePointing) {
  // A process that holds no interval builds its pointing from empty arrays.
  const Pointing p = Pointing::from_weights({}, {}, 3, 12);
  EXPECT_FALSE(p.weights_in_table());
  EXPECT_EQ(p.n_samples(), 0u);
  std::vector<double> map(p.cols(), 1.0);
  p.point_add(nullptr, 0, 0, map);
  EXPECT_TRUE(map.empty());
}

TEST(PointingWeights, TheTableTellsPairsApartByTheirBits) {
  // 0.0 and −0.0 compare equal but are different doubles: both are kept.
  const std::vector<int64_t> sky{0, 1, 0, 1};
  const std::vector<double> w{1.0, 0.0, 1.0, -0.0, 1.0, 0.0, 1.0, -0.0};
  const Pointing p = Pointing::from_weights(sky, w, 3, 2);
  ASSERT_TRUE(p.weights_in_table());
  EXPECT_EQ(p.weight_pairs(), 2u);
  EXPECT_FALSE(std::signbit(p.qu_weight(0)[1]));
  EXPECT_TRUE(std::signbit(p.qu_weight(1)[1]));
}

TEST(Pointing, ChecksOperandSizes) {
  const auto d = test::tiny_data({50}, 10, 1);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  std::vector<double> x(p.cols() + 1), y(p.rows());
  EXPECT_THROW(p.apply(x, y), std::invalid_argument);
}

}  // namespace
}  // namespace mm
