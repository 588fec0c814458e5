#include "plots/healpix_image.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "plots/gnuplot.hpp"
#include "plots/map_projection.hpp"
#include "plots/map_raster.hpp"

namespace mm::plots {
namespace {

constexpr double pi = std::numbers::pi;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

// Number of ticks in the script's `set cbtics (…)` line.
std::size_t cbtick_count(const std::string& script) {
  std::smatch m;
  if (!std::regex_search(script, m, std::regex("set cbtics \\(([^)]*)\\)"))) return 0;
  return count(m[1].str(), ",") + 1;
}

std::vector<double> sky(int64_t nside) {
  std::vector<double> m(12 * static_cast<std::size_t>(nside) * nside);
  for (std::size_t p = 0; p < m.size(); ++p) m[p] = 100 * std::sin(0.01 * static_cast<double>(p));
  return m;
}

TEST(HealpixMapScript, FullSkyHasA30DegreeGraticuleAndSeveralColourbarTicks) {
  const auto map = sky(16);
  const auto proj = MapProjection::mollweide(0, 800);
  const MapImage style{"sky", "μK", false, 800};
  const std::string s = healpix_map_script(rasterize(map, proj, false), proj, style, "a.png", "a.bin");
  EXPECT_NE(s.find("$graticule << EOD"), std::string::npos);
  EXPECT_NE(s.find("$graticule with lines"), std::string::npos);
  // Meridians every 30° (the one at 180° is the outline here) and parallels at ±30°, ±60°, labelled.
  for (const char* label : {"'60°'", "'30°'", "'-30°'", "'-60°'", "'0°'", "'90°'", "'-150°'", "'150°'"})
    EXPECT_NE(s.find(std::string("set label ") + label), std::string::npos) << label;
  EXPECT_GE(cbtick_count(s), 4u);
  EXPECT_NE(s.find("set cblabel 'μK'"), std::string::npos);
  EXPECT_NE(s.find(palette_command(Palette::diverging)), std::string::npos);
  // Symmetric about zero for the diverging palette.
  EXPECT_NE(s.find("set cbrange [-"), std::string::npos);
}

TEST(HealpixMapScript, UnseenCellsAreDrawnGreyUnderTheValues) {
  const auto map = sky(16);
  const auto proj = MapProjection::mollweide(0, 200);
  const std::string s = healpix_map_script(rasterize(map, proj, false), proj, {"t", "μK", false, 200}, "a.png", "a.bin");
  // The projection's area in grey (0xbd = 189) behind the values, which are
  // NaN, so transparent, on unobserved cells: Mollweide's ellipse here, a
  // patch's box below. One object, not a grey layer of every cell.
  EXPECT_NE(s.find("set object 1 ellipse at 0,0 size 4,2 behind fillcolor rgb '#bdbdbd'"), std::string::npos) << s;
  EXPECT_NE(s.find("using ($2 == 2 ? $1 : NaN) with image"), std::string::npos);
  EXPECT_EQ(s.find("rgbalpha"), std::string::npos);
  const double rad = 3.14159265358979 / 180;
  const auto patch = MapProjection::lonlat_box(10 * rad, 20 * rad, -5 * rad, 5 * rad, 200);
  const std::string b =
      healpix_map_script(rasterize(map, patch, false), patch, {"t", "μK", false, 200}, "a.png", "a.bin");
  EXPECT_NE(b.find("set object 1 rectangle from "), std::string::npos) << b;
  EXPECT_NE(b.find("behind fillcolor rgb '#bdbdbd'"), std::string::npos) << b;
}

TEST(HealpixMapScript, HitsUseTheSequentialPaletteOnALogScale) {
  std::vector<double> hits(12 * 16 * 16, NAN);
  for (std::size_t p = 0; p < 1000; ++p) hits[p] = 40 + static_cast<double>(p % 380);
  const auto proj = choose_projection(hits, 400, true);
  const std::string s =
      healpix_map_script(rasterize(hits, proj, true), proj, {"hits", "samples per pixel", true, 400}, "h.png", "h.bin");
  EXPECT_NE(s.find(palette_command(Palette::sequential)), std::string::npos);
  EXPECT_NE(s.find("set logscale cb"), std::string::npos);
  EXPECT_GE(cbtick_count(s), 3u);
}

TEST(HealpixMapScript, APatchHasALabelledGridAtARoundStep) {
  std::vector<double> map(12 * 64 * 64, -1.6375e30);
  map[20000] = map[20001] = map[20300] = 1.0;
  const auto proj = choose_projection(map, 400, false);
  ASSERT_FALSE(proj.full_sky());
  const std::string s = healpix_map_script(rasterize(map, proj, false), proj, {"patch", "μK", false, 400}, "p.png", "p.bin");
  EXPECT_NE(s.find("set grid xtics ytics front"), std::string::npos);
  EXPECT_NE(s.find("format '%g°'"), std::string::npos);
}

TEST(RenderHealpixMap, WritesThePngAndItsScriptAndRemovesTheRaster) {
  if (!gnuplot_available()) GTEST_SKIP() << "no gnuplot";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mm_plots_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<double> map = sky(32);
  for (std::size_t p = 0; p < map.size() / 3; ++p) map[p] = -1.6375e30;
  render_healpix_map(map, (dir / "m.png").string(), {"test", "μK", false, 300});
  EXPECT_GT(fs::file_size(dir / "m.png"), 1000u);
  EXPECT_TRUE(fs::exists(dir / "m.gp"));
  EXPECT_FALSE(fs::exists(dir / "m.bin"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mm::plots
