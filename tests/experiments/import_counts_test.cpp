// count_import against the pixels it reads: the distinct pixels, the runs of
// one pixel across its blocks of 65,536 rows, and the weight pairs.
#include "experiments/io/import_counts.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <vector>

#include "experiments/io/npy_file.hpp"
#include "solver/pixel_runs.hpp"

namespace mm::exp {
namespace {

namespace fs = std::filesystem;

class ImportCountsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("import_counts_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // n samples whose runs of one pixel have lengths 1, 2, …, 29, 1, 2, …, so
  // that runs straddle the blocks' edges; 4 weight pairs, or `pairs`.
  InputSpec write(std::size_t n, int n_stokes, int pairs = 4) {
    pixels_.clear();
    int64_t p = 0;
    for (std::size_t len = 1; pixels_.size() < n; len = len % 29 + 1, p = (p * 7 + 13) % 3000)
      for (std::size_t k = 0; k < len && pixels_.size() < n; ++k) pixels_.push_back(p);
    InputSpec in;
    in.dir = dir_.string();
    in.nside = 16;  // 3072 sky pixels
    in.n_stokes = n_stokes;
    in.samples = n;
    in.pixels = (dir_ / "pixels.npy").string();
    in.weights = (dir_ / "weights.npy").string();
    write_npy(in.pixels, pixels_, {n});
    std::vector<double> w(3 * n);
    for (std::size_t t = 0; t < n; ++t) {
      const double angle = 0.3 * static_cast<double>(t % static_cast<std::size_t>(pairs));
      w[3 * t] = 1.0;
      w[3 * t + 1] = std::cos(angle);
      w[3 * t + 2] = std::sin(angle);
    }
    write_npy(in.weights, w, {n, 3});
    return in;
  }

  fs::path dir_;
  std::vector<int64_t> pixels_;
};

TEST_F(ImportCountsTest, CountsTheDistinctPixelsAndTheRunsOfOnePixelAcrossBlocks) {
  const InputSpec in = write(200000, 3);  // three blocks of 65,536 and a part
  const ImportCounts c = count_import(in);
  const std::vector<int32_t> as32(pixels_.begin(), pixels_.end());
  EXPECT_EQ(c.pixel_runs, PixelRuns::count(as32));
  EXPECT_EQ(c.pixel_runs, PixelRuns::of(as32).size());  // 15 samples a run: P holds them
  EXPECT_EQ(c.observed_pixels, std::set<int64_t>(pixels_.begin(), pixels_.end()).size());
  EXPECT_TRUE(c.weights_tabled);
}

TEST_F(ImportCountsTest, CountsRunsForIntensityOnlyAndWeightsPastTheTableAsDense) {
  const InputSpec i_only = write(70000, 1);
  const std::vector<int32_t> as32(pixels_.begin(), pixels_.end());
  EXPECT_EQ(count_import(i_only).pixel_runs, PixelRuns::count(as32));
  const InputSpec many_pairs = write(70000, 3, 300);
  EXPECT_FALSE(count_import(many_pairs).weights_tabled);
}

}  // namespace
}  // namespace mm::exp
