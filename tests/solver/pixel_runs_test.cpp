#include "solver/pixel_runs.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <utility>

#include "solver/pointing.hpp"
#include "solver/pointing_avx512.hpp"
#include "same_pointing.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

TEST(PixelRuns, AreTheMaximalRunsOfEqualIndex) {
  const std::vector<int32_t> pix{3, 3, 3, 3, -1, -1, -1, -1, -1, 5, 5, 5, 5, 3, 3, 3};
  const PixelRuns r = PixelRuns::of(pix);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(std::vector<uint32_t>(r.starts(), r.starts() + 5), (std::vector<uint32_t>{0, 4, 9, 13, 16}));
  EXPECT_EQ(std::vector<int32_t>(r.pixels(), r.pixels() + 4), (std::vector<int32_t>{3, -1, 5, 3}));
  const std::vector<std::size_t> run_of_sample{0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3};
  for (std::size_t t = 0; t < pix.size(); ++t) EXPECT_EQ(r.run_of(t), run_of_sample[t]) << "sample " << t;
  EXPECT_EQ(r.bytes(), 5 * 4 + 4 * 4u);
}

TEST(PixelRuns, AreNotHeldWhereTheyAverageFewerThanFourSamples) {
  std::vector<int32_t> pix;
  for (int p = 0; p < 10; ++p) pix.insert(pix.end(), 4, p);
  EXPECT_EQ(PixelRuns::of(pix).size(), 10u);  // exactly 4 a run
  pix.push_back(11);
  EXPECT_TRUE(PixelRuns::of(pix).empty());  // 41 samples in 11 runs
  EXPECT_TRUE(PixelRuns::of({}).empty());
}

// Samples in runs of one pixel of every length around the kernels' 16-sample
// step (1 … 40), neighbouring runs on different pixels, angles on `pairs`
// equal steps of 180°/pairs, changing every sample as the fast schedule does.
test::TinyData runs_data(int pairs, unsigned seed) {
  auto d = test::tiny_data({1}, 50, seed, 3);
  d.sky_pixel.clear();
  d.psi.clear();
  const std::vector<std::size_t> lengths{1, 2, 7, 15, 16, 17, 31, 32, 33, 40, 5, 3, 8, 9, 24};
  int64_t pixel = 0;
  for (int rep = 0; rep < 3; ++rep)
    for (const std::size_t len : lengths) {
      pixel = (pixel + 1 + static_cast<int64_t>(len * 7 + static_cast<std::size_t>(rep)) % 48) % 50;
      d.sky_pixel.insert(d.sky_pixel.end(), len, pixel);
    }
  for (std::size_t t = 0; t < d.sky_pixel.size(); ++t)
    d.psi.push_back(std::numbers::pi / pairs * static_cast<double>(t % static_cast<std::size_t>(pairs)));
  return d;
}

// 4 pairs take the AVX-512 kernels on a CPU that has it, 12 the plain loops
// over the runs; both must give the sample-walking kernels' bits, before and
// after pixels are removed (runs of −1 then sit beside each other).
TEST(PixelRuns, TheirKernelsAreBitForBitTheSampleWalkingOnesOnEveryWindow) {
  for (const int pairs : {4, 12}) {
    SCOPED_TRACE(std::to_string(pairs) + " pairs" +
                 (pairs <= static_cast<int>(avx512::kMaxPairs) && avx512::available() ? " (AVX-512)" : ""));
    const auto d = runs_data(pairs, 5);
    Pointing p = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
    ASSERT_TRUE(p.weights_in_table());
    ASSERT_EQ(p.weight_pairs(), static_cast<std::size_t>(pairs));
    ASSERT_TRUE(p.walks_runs());
    const Pointing reference = p.without_runs();
    ASSERT_FALSE(reference.walks_runs());
    test::expect_same_products_on_every_window(p, reference);
    EXPECT_TRUE(test::dense_pointing(p).isApprox(test::dense_pointing(p.with_dense_weights()), 0.0));

    std::vector<char> drop(p.n_pixels(), 0);
    for (std::size_t k = 0; k < drop.size(); k += 3) drop[k] = 1;
    p.remove_pixels(drop);
    ASSERT_TRUE(p.walks_runs());
    test::expect_same_products_on_every_window(p, p.without_runs());
  }
}

TEST(PixelRuns, CountInTheBytesPerSample) {
  const auto d = runs_data(4, 6);
  const Pointing p = Pointing::build(d.sky_pixel, d.psi, 3, d.n_sky);
  const double runs = 3.0 * 15;
  const double n = static_cast<double>(p.n_samples());
  EXPECT_DOUBLE_EQ(p.bytes_per_sample(), 5.0 + (8 * runs + 4) / n);
  EXPECT_DOUBLE_EQ(p.without_runs().bytes_per_sample(), 5.0);
}

}  // namespace
}  // namespace mm
