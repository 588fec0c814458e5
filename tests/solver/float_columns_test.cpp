#include "solver/float_columns.hpp"

#include <gtest/gtest.h>

#include "tiny_problem.hpp"

namespace mm {
namespace {

// r = 7: one group of four columns and three left over.
TEST(FloatColumns, ProductsMatchTheDoubleMatrixToFloatRounding) {
  const std::size_t n = 101, r = 7;
  const auto m = test::random_vector(n * r, 1);
  const FloatColumns f(m, n, r);
  const Eigen::Map<const Eigen::MatrixXd> md(m.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(r));
  const auto e = test::random_vector(r, 2), v = test::random_vector(n, 3);

  std::vector<double> out(n, 0.25);
  f.add_product(e, out);
  const Eigen::VectorXd want = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), 0.25) + md * test::as_eigen(e);
  EXPECT_LT((test::as_eigen(out) - want).norm(), 1e-7 * want.norm());

  std::vector<double> c(r);
  f.transpose_product(v, c);
  const Eigen::VectorXd want_c = md.transpose() * test::as_eigen(v);
  EXPECT_LT((test::as_eigen(c) - want_c).norm(), 1e-7 * want_c.norm());
  EXPECT_EQ(f.bytes(), n * r * sizeof(float));
}

TEST(FloatColumns, TransposeIsTheAdjointOfTheProduct) {
  // Exactly the same stored matrix in both: ⟨M e, v⟩ = ⟨e, Mᵀ v⟩ to double round-off.
  const std::size_t n = 64, r = 9;
  const FloatColumns f(test::random_vector(n * r, 4), n, r);
  const auto e = test::random_vector(r, 5), v = test::random_vector(n, 6);
  std::vector<double> me(n, 0.0), mtv(r);
  f.add_product(e, me);
  f.transpose_product(v, mtv);
  const double a = test::as_eigen(me).dot(test::as_eigen(v)), b = test::as_eigen(e).dot(test::as_eigen(mtv));
  EXPECT_NEAR(a, b, 1e-13 * std::abs(a));
}

TEST(FloatColumns, ChecksOperandSizes) {
  const FloatColumns f(std::vector<double>(12, 1.0), 4, 3);
  std::vector<double> e(2), out(4);
  EXPECT_THROW(f.add_product(e, out), std::logic_error);
  std::vector<double> v(5), c(3);
  EXPECT_THROW(f.transpose_product(v, c), std::logic_error);
}

}  // namespace
}  // namespace mm
