// sky_at_pixels on one process: the maps' values at the pixels asked, in
// their order, I or I Q U. (Its exchange between processes, where only the
// first holds the maps, is checked through mpirun by the mpi label's
// MpiResultsDoNotDependOnTheProcessCount: a wrong value there changes the TOD.)
#include "experiments/run/sky_at_pixels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mm::exp {
namespace {

sim::SkyMaps numbered_sky(int nside) {
  sim::SkyMaps s;
  s.nside = nside;
  for (int p = 0; p < 12 * nside * nside; ++p) {
    s.i.push_back(p);
    s.q.push_back(1e3 + p);
    s.u.push_back(-std::sqrt(p + 1.0));
  }
  return s;
}

TEST(SkyAtPixels, ReadsTheMapsAtThePixelsInTheirOrder) {
  const sim::SkyMaps sky = numbered_sky(4);
  const std::vector<int64_t> pixels{191, 0, 7, 7, 100};
  const SerialCommunicator one;
  for (const SkyHolders holders : {SkyHolders::every_process, SkyHolders::first_process}) {
    const auto iqu = sky_at_pixels(sky, holders, pixels, 3, one);
    ASSERT_EQ(iqu.size(), 3 * pixels.size());
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const auto s = static_cast<std::size_t>(pixels[k]);
      EXPECT_EQ(iqu[3 * k], sky.i[s]);
      EXPECT_EQ(iqu[3 * k + 1], sky.q[s]);
      EXPECT_EQ(iqu[3 * k + 2], sky.u[s]);
    }
    const auto i_only = sky_at_pixels(sky, holders, pixels, 1, one);
    ASSERT_EQ(i_only.size(), pixels.size());
    for (std::size_t k = 0; k < pixels.size(); ++k) EXPECT_EQ(i_only[k], sky.i[static_cast<std::size_t>(pixels[k])]);
  }
  EXPECT_TRUE(sky_at_pixels(sky, SkyHolders::first_process, {}, 3, one).empty());
}

}  // namespace
}  // namespace mm::exp
