#include "solver/pointing_builder.hpp"

#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <stdexcept>

#include "same_pointing.hpp"
#include "tiny_problem.hpp"

namespace mm {
namespace {

// Everything a Pointing holds, compared value by value (bit for bit).
void expect_same(const Pointing& got, const Pointing& want) { test::expect_same_pointing(got, want); }

// The rows [b, e) of d, added as one block.
void add_rows(PointingBuilder& builder, const test::TinyData& d, const std::vector<double>& qu, std::size_t b,
              std::size_t e, int n_stokes) {
  builder.add(std::span<const int64_t>(d.sky_pixel).subspan(b, e - b),
              n_stokes == 3 ? std::span<const double>(qu).subspan(2 * b, 2 * (e - b)) : std::span<const double>());
}

// Blocks of any size, the last one short, give what from_weights makes of all
// the rows at once: with a table (45° steps), dense (random angles, so the
// table overflows in the first block), and for I alone.
TEST(PointingBuilder, BlocksGiveThePointingOfAllTheRowsAtOnce) {
  auto stepped = test::tiny_data({700}, 50, 3, 3);
  for (std::size_t t = 0; t < stepped.psi.size(); ++t)
    stepped.psi[t] = std::numbers::pi / 4 * static_cast<double>((t / 3) % 4);
  const auto random = test::tiny_data({700}, 50, 4, 3);
  for (const test::TinyData* d : std::array<const test::TinyData*, 2>{&stepped, &random})
    for (const int ns : {3, 1}) {
      const std::vector<double> qu = Pointing::polariser_weights(d->psi);
      const Pointing want = Pointing::from_weights(d->sky_pixel, ns == 3 ? qu : std::vector<double>{}, ns, d->n_sky);
      for (const std::size_t block : {std::size_t{1}, std::size_t{64}, std::size_t{300}, std::size_t{700}}) {
        PointingBuilder builder(ns, d->n_sky);
        for (std::size_t b = 0; b < d->sky_pixel.size(); b += block)
          add_rows(builder, *d, qu, b, std::min(d->sky_pixel.size(), b + block), ns);
        EXPECT_EQ(builder.samples(), d->sky_pixel.size());
        SCOPED_TRACE("block " + std::to_string(block) + ", stokes " + std::to_string(ns));
        expect_same(builder.finish(), want);
      }
    }
  EXPECT_TRUE(Pointing::from_weights(stepped.sky_pixel, Pointing::polariser_weights(stepped.psi), 3, stepped.n_sky)
                  .weights_in_table());
  EXPECT_FALSE(Pointing::from_weights(random.sky_pixel, Pointing::polariser_weights(random.psi), 3, random.n_sky)
                   .weights_in_table());
}

// The table overflows in a later block: the samples already tabled go dense
// with the very doubles of their pairs.
TEST(PointingBuilder, ATableThatOverflowsInALaterBlockGoesDenseWithTheSameDoubles) {
  // 600 samples on 4 pairs (45° steps), then 300 samples of 300 new pairs.
  const std::size_t first = 600, n = first + 300;
  std::vector<int64_t> sky(n);
  std::vector<double> psi(n);
  for (std::size_t t = 0; t < n; ++t) {
    sky[t] = static_cast<int64_t>(t % 7);
    psi[t] = t < first ? std::numbers::pi / 4 * static_cast<double>(t % 4) : 0.001 * static_cast<double>(t);
  }
  const auto qu = Pointing::polariser_weights(psi);
  PointingBuilder builder(3, 7);
  builder.add(std::span<const int64_t>(sky).first(first), std::span<const double>(qu).first(2 * first));
  builder.add(std::span<const int64_t>(sky).subspan(first), std::span<const double>(qu).subspan(2 * first));
  const Pointing got = builder.finish();
  EXPECT_FALSE(got.weights_in_table());
  expect_same(got, Pointing::from_weights(sky, qu, 3, 7));
}

// From the angles (a simulated scan, streamed), in blocks of any size: what
// Pointing::build makes of all the angles at once, tabled for 45° steps and
// dense for angles of more than 256 pairs, and for I alone.
TEST(PointingBuilder, BlocksOfAnglesGiveWhatBuildMakesOfAllTheAngles) {
  auto stepped = test::tiny_data({700}, 50, 5, 3);
  for (std::size_t t = 0; t < stepped.psi.size(); ++t)
    stepped.psi[t] = std::numbers::pi / 4 * static_cast<double>((t / 3) % 4);
  const auto random = test::tiny_data({700}, 50, 6, 3);
  for (const test::TinyData* d : std::array<const test::TinyData*, 2>{&stepped, &random})
    for (const int ns : {3, 1}) {
      const Pointing want = Pointing::build(d->sky_pixel, d->psi, ns, d->n_sky);
      for (const std::size_t block : {std::size_t{1}, std::size_t{64}, std::size_t{700}}) {
        PointingBuilder builder(ns, d->n_sky);
        for (std::size_t b = 0; b < d->sky_pixel.size(); b += block) {
          const std::size_t e = std::min(d->sky_pixel.size(), b + block);
          builder.add_angles(std::span<const int64_t>(d->sky_pixel).subspan(b, e - b),
                             std::span<const double>(d->psi).subspan(b, e - b));
        }
        SCOPED_TRACE("block " + std::to_string(block) + ", stokes " + std::to_string(ns));
        expect_same(builder.finish(), want);
      }
    }
  EXPECT_TRUE(Pointing::build(stepped.sky_pixel, stepped.psi, 3, stepped.n_sky).weights_in_table());
  EXPECT_FALSE(Pointing::build(random.sky_pixel, random.psi, 3, random.n_sky).weights_in_table());
  PointingBuilder short_angles(3, 50);
  EXPECT_THROW(short_angles.add_angles(std::vector<int64_t>{1, 2}, std::vector<double>{0.0}), std::invalid_argument);
}

TEST(PointingBuilder, RefusesAPixelOutsideTheSkyAndWeightsOfTheWrongLength) {
  PointingBuilder builder(3, 12);
  const std::vector<int64_t> ok{0, 11}, bad{3, 12};
  const std::vector<double> two_pairs{1, 0, 0, 1}, one_pair{1, 0};
  builder.add(ok, two_pairs);
  EXPECT_THROW(builder.add(bad, two_pairs), std::invalid_argument);
  EXPECT_THROW(builder.add(ok, one_pair), std::invalid_argument);
  EXPECT_THROW(PointingBuilder(2, 12), std::invalid_argument);
}

TEST(PointingBuilder, NoSamplesGiveAnEmptyDensePointing) {
  PointingBuilder builder(3, 12);
  const Pointing p = builder.finish();
  EXPECT_EQ(p.n_samples(), 0u);
  EXPECT_FALSE(p.weights_in_table());
  EXPECT_EQ(p.n_pixels(), 0u);
}

}  // namespace
}  // namespace mm
