#pragma once
// Two pointings compared value by value, bit for bit: shared by the tests of
// every way a Pointing is built (from weights, block by block, streamed).
#include <gtest/gtest.h>

#include "solver/pointing.hpp"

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

}  // namespace mm::test
