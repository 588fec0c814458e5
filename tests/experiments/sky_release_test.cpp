// Each run keeps only the input sky at its solved pixels for the map error,
// and the sky cache frees the full maps once the next run of the sweep
// simulates from another sky (issue 17): a sky synthesised again after a
// release, or kept across runs, gives every map error bit for bit as a run of
// its own. (The import's sky, read in blocks at the solved pixels, is checked
// against the simulation's map errors in problem_export_test.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "run_mapmaker.hpp"
#include "tiny_experiment.hpp"

namespace {

using mm::test::mapmaker;
using mm::test::read_tsv;

class SkyRelease : public mm::test::ScratchDirTest {
 protected:
  SkyRelease() : ScratchDirTest("sky_release") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::ofstream(dir_ / "tiny.yaml") << mm::test::tiny_yaml("{lambda_t: 128}", "output: {plots: false}\n");
  }
  // The map-error cells of every row of a run's runs.tsv.
  std::vector<std::vector<std::string>> map_errors(const char* out, std::vector<std::string> sets) const {
    std::vector<std::string> args{"run", "tiny.yaml", "--out", out};
    for (auto& s : sets) args.insert(args.end(), {"--set", s});
    const auto r = mapmaker(args, dir_);
    EXPECT_EQ(r.status, 0) << r.output;
    const auto rows = read_tsv(dir_ / out / "runs.tsv");
    auto col = [&](const char* name) {
      return static_cast<std::size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
    };
    std::vector<std::vector<std::string>> errs;
    for (std::size_t i = 1; i < rows.size(); ++i)
      errs.push_back({rows[i][col("map_err_i_uk")], rows[i][col("map_err_qu_uk")], rows[i][col("iterations")]});
    return errs;
  }
};

TEST_F(SkyRelease, ASkyFreedAndSynthesisedAgainGivesTheSameMapError) {
  // Run 2's sky differs, so run 1's is freed and synthesised again for run 3.
  const auto sweep = map_errors("sweep", {"sweep.sky.seed=[1, 2, 1]"});
  ASSERT_EQ(sweep.size(), 3u);
  EXPECT_EQ(sweep[0], sweep[2]);
  EXPECT_NE(sweep[0][0], sweep[1][0]);
  EXPECT_EQ(map_errors("alone", {"sky.seed=2"}).at(0), sweep[1]);
}

TEST_F(SkyRelease, ASkyKeptAcrossRunsGivesTheMapErrorOfARunOfItsOwn) {
  const auto sweep = map_errors("sweep", {"sweep.noise.fknee_hz=[0.5, 1.0]"});
  ASSERT_EQ(sweep.size(), 2u);
  EXPECT_EQ(map_errors("alone", {"noise.fknee_hz=1.0"}).at(0), sweep[1]);
}

}  // namespace
