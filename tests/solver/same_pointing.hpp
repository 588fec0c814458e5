#pragma once
// Two pointings compared value by value, bit for bit: shared by the tests of
// every way a Pointing is built (from weights, block by block, streamed) and
// of every way its products are made (dense or tabled weights, samples or runs).
#include <gtest/gtest.h>

#include <vector>

#include "solver/pointing.hpp"
#include "tiny_problem.hpp"

namespace mm::test {

inline void expect_same_pointing(const Pointing& got, const Pointing& want) {
  ASSERT_EQ(got.n_stokes(), want.n_stokes());
  ASSERT_EQ(got.n_samples(), want.n_samples());
  EXPECT_EQ(got.sky_pixels(), want.sky_pixels());
  EXPECT_EQ(got.weights_in_table(), want.weights_in_table());
  EXPECT_EQ(got.weight_pairs(), want.weight_pairs());
  EXPECT_DOUBLE_EQ(got.bytes_per_sample(), want.bytes_per_sample());
  for (std::size_t t = 0; t < got.n_samples(); ++t) {
    ASSERT_EQ(got.pixel_index()[t], want.pixel_index()[t]) << "sample " << t;
    if (got.n_stokes() == 3) {
      ASSERT_EQ(got.qu_weight(t), want.qu_weight(t)) << "sample " << t;
    }
  }
}

// The de-pointing and the pointing of both on every window [b, e) between
// sample offsets 13 apart (and 1, 15–17, n − 1), as A·x's blocks cut them,
// bit for bit.
inline void expect_same_products_on_every_window(const Pointing& got, const Pointing& want) {
  ASSERT_EQ(got.n_samples(), want.n_samples());
  ASSERT_EQ(got.cols(), want.cols());
  const std::size_t n = got.n_samples();
  const auto x = random_vector(got.cols(), 21), y = random_vector(n, 22);
  std::vector<std::size_t> cuts;
  for (std::size_t t = 0; t <= n; t += 13) cuts.push_back(t);
  cuts.insert(cuts.end(), {1, 15, 16, 17, n - 1, n});
  for (const std::size_t b : cuts)
    for (const std::size_t e : cuts) {
      if (e <= b || e > n) continue;
      std::vector<double> out_g(e - b), out_w(e - b), map_g(got.cols(), 0.25), map_w(got.cols(), 0.25);
      got.depoint(x, b, e, out_g.data());
      want.depoint(x, b, e, out_w.data());
      ASSERT_EQ(out_g, out_w) << "de-pointing [" << b << ", " << e << ")";
      got.point_add(y.data() + b, b, e, map_g);
      want.point_add(y.data() + b, b, e, map_w);
      ASSERT_EQ(map_g, map_w) << "pointing [" << b << ", " << e << ")";
    }
}

}  // namespace mm::test
