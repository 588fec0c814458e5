#include "plots/map_colours.hpp"

#include <gtest/gtest.h>

namespace mm::plots {
namespace {

TEST(ColourbarTicks, ALinearRangeGetsFourToEightRoundTicks) {
  for (const auto& [lo, hi] : {std::pair{-312.0, 312.0}, {0.0, 1.0}, {-0.004, 0.017}, {3.0, 3.5}}) {
    const auto t = colourbar_ticks(lo, hi, false);
    EXPECT_GE(t.size(), 4u) << lo << ", " << hi;
    EXPECT_LE(t.size(), 8u) << lo << ", " << hi;
    for (double v : t) EXPECT_TRUE(v >= lo - 1e-12 && v <= hi + 1e-12) << v;
  }
  const auto t = colourbar_ticks(-300, 300, false);
  EXPECT_EQ(t, (std::vector<double>{-300, -200, -100, 0, 100, 200, 300}));
}

TEST(ColourbarTicks, ANarrowLogRangeStillGetsSeveralTicks) {
  // Hit maps often span about a decade (the old plots showed a single "100").
  EXPECT_EQ(colourbar_ticks(40, 420, true), (std::vector<double>{50, 100, 200, 300}));
  EXPECT_EQ(colourbar_ticks(1, 5000, true), (std::vector<double>{1, 10, 100, 1000}));
  EXPECT_GE(colourbar_ticks(110, 180, true).size(), 4u);
}

TEST(ColourbarTicks, AShortBarGetsFewerTicks) {
  EXPECT_EQ(colourbar_ticks(4, 300, true, 3), (std::vector<double>{10, 100}));
  EXPECT_LE(colourbar_ticks(-312, 312, false, 3).size(), 3u);
  EXPECT_GE(colourbar_ticks(-312, 312, false, 3).size(), 2u);
}

TEST(ColourbarTicks, CbticsListsEveryTickWithItsLabel) {
  EXPECT_EQ(cbtics_command({50, 100, 200}), "set cbtics ('50' 50, '100' 100, '200' 200)\n");
}

TEST(Palette, BothPalettesAreDefinedByControlPointsNotARainbowFormula) {
  for (Palette p : {Palette::diverging, Palette::sequential}) {
    const std::string s = palette_command(p);
    EXPECT_EQ(s.rfind("set palette defined (", 0), 0u) << s;
    EXPECT_EQ(s.find("rgbformulae"), std::string::npos);
  }
  EXPECT_NE(palette_command(Palette::diverging), palette_command(Palette::sequential));
}

}  // namespace
}  // namespace mm::plots
