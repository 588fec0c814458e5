#include "solver/ritz_accumulator.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace mm {
namespace {

// m vectors streamed one at a time give V Y, whatever m is against the block
// (a partial last block, exactly one block, fewer than one).
TEST(RitzAccumulator, StreamedVectorsGiveTheProductWithY) {
  for (const int m : {37, 16, 5}) {
    const Eigen::Index n = 50, k = 4;
    const Eigen::MatrixXd v = Eigen::MatrixXd::Random(n, m), av = Eigen::MatrixXd::Random(n, m);
    const Eigen::MatrixXd y = Eigen::MatrixXd::Random(m, k);
    RitzAccumulator acc(y, static_cast<std::size_t>(n), true);
    for (int i = 0; i < m; ++i) {
      acc.on_vector(i, {v.col(i).data(), static_cast<std::size_t>(n)});
      acc.on_product(i, {av.col(i).data(), static_cast<std::size_t>(n)});
    }
    acc.finish();
    const Eigen::MatrixXd u = Eigen::Map<const Eigen::MatrixXd>(acc.u().data(), n, k);
    const Eigen::MatrixXd au = Eigen::Map<const Eigen::MatrixXd>(acc.au().data(), n, k);
    EXPECT_LT((u - v * y).cwiseAbs().maxCoeff(), 1e-13) << "m = " << m;
    EXPECT_LT((au - av * y).cwiseAbs().maxCoeff(), 1e-13) << "m = " << m;
  }
}

TEST(RitzAccumulator, IgnoresProductsItWasNotAskedFor) {
  const Eigen::MatrixXd y = Eigen::MatrixXd::Ones(2, 1);
  RitzAccumulator acc(y, 3, false);
  EXPECT_FALSE(acc.wants_products());
  const std::vector<double> v{1, 2, 3};
  acc.on_vector(0, v);
  acc.on_product(0, v);
  acc.on_vector(1, v);
  acc.finish();
  EXPECT_EQ(acc.u(), (std::vector<double>{2, 4, 6}));
  EXPECT_TRUE(acc.au().empty());
}

TEST(RitzAccumulator, RefusesVectorsOutOfOrderOrTooFewOrTooMany) {
  const Eigen::MatrixXd y = Eigen::MatrixXd::Ones(2, 1);
  const std::vector<double> v{1, 2, 3}, short_v{1, 2};
  {
    RitzAccumulator acc(y, 3, false);
    EXPECT_THROW(acc.on_vector(1, v), std::logic_error);
    EXPECT_THROW(acc.on_vector(0, short_v), std::logic_error);
  }
  {
    RitzAccumulator acc(y, 3, false);
    acc.on_vector(0, v);
    EXPECT_THROW(acc.finish(), std::logic_error);
    acc.on_vector(1, v);
    EXPECT_THROW(acc.on_vector(2, v), std::logic_error);
  }
  {
    RitzAccumulator acc(y, 3, true);
    acc.on_vector(0, v);
    acc.on_vector(1, v);
    EXPECT_THROW(acc.finish(), std::logic_error);  // no products came
  }
}

}  // namespace
}  // namespace mm
