// Bad data stop a run with a message naming where, and a non-zero exit: each
// class of bad data is crafted as an import (the .npy files written here) from
// a small problem that solves, so each failure is due to the one change made.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "experiments/io/npy_file.hpp"
#include "experiments/run/time_domain_arrays.hpp"
#include "experiments/run/validate_problem.hpp"
#include "run_mapmaker.hpp"

namespace {

namespace fs = std::filesystem;
using mm::exp::write_npy;
using mm::test::mapmaker;

constexpr int kNside = 4;               // 192 pixels
constexpr std::size_t kSamples = 1200;  // two intervals of 600
constexpr std::size_t kLambda = 16;

// A small IQU problem: four polariser angles per pixel visit, white-ish noise.
struct Arrays {
  std::vector<int64_t> pixels, intervals{0, 600, 600, 1200};
  std::vector<double> weights, tod, rows;
  std::size_t n = kSamples, k = 2;

  Arrays() {
    for (std::size_t t = 0; t < n; ++t) {
      pixels.push_back(static_cast<int64_t>((t / 4) % 192));
      const double psi = 0.25 * M_PI * static_cast<double>(t % 4);
      weights.insert(weights.end(), {1.0, std::cos(2 * psi), std::sin(2 * psi)});
      tod.push_back(1e-5 * std::sin(0.01 * static_cast<double>(t)));
    }
    for (std::size_t j = 0; j < k; ++j)
      for (std::size_t l = 0; l <= kLambda; ++l) rows.push_back(l == 0 ? 1e9 : -2e7 / static_cast<double>(l * l));
  }
};

class BadData : public mm::test::ScratchDirTest {
 protected:
  BadData() : ScratchDirTest("bad") {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    fs::create_directories(dir_ / "in");
    std::ofstream(dir_ / "imp.yaml") << "name: imp\ninput: {dir: in}\noutput: {plots: false}\n";
  }

  // Writes the arrays and a manifest that describes them as they are.
  void write(const Arrays& a, const std::string& tod_dtype = "<f8") {
    const fs::path d = dir_ / "in";
    write_npy((d / "pixels.npy").string(), std::span<const int64_t>(a.pixels), {a.pixels.size()});
    write_npy((d / "weights.npy").string(), std::span<const double>(a.weights), {a.weights.size() / 3, 3});
    write_npy((d / "tod.npy").string(), std::span<const double>(a.tod), {a.tod.size()});
    write_npy((d / "intervals.npy").string(), std::span<const int64_t>(a.intervals), {a.k, 2});
    write_npy((d / "ninv_rows.npy").string(), std::span<const double>(a.rows), {a.k, kLambda + 1});
    auto shape = [](std::size_t r, std::size_t c = 0) {
      std::string s("[");
      s += std::to_string(r);
      if (c) s.append(", ").append(std::to_string(c));
      return s.append("]");
    };
    std::ofstream(d / "manifest.yaml")
        << "format: mapmaker-problem\nformat_version: 1\nnside: " << kNside
        << "\nordering: RING\nstokes: IQU\nsample_rate_hz: 50\nlambda_t: " << kLambda << "\nunits: K_CMB\narrays:\n"
        << "  pixels: {file: pixels.npy, dtype: <i8, shape: " << shape(a.pixels.size()) << "}\n"
        << "  weights: {file: weights.npy, dtype: <f8, shape: " << shape(a.weights.size() / 3, 3) << "}\n"
        << "  tod: {file: tod.npy, dtype: " << tod_dtype << ", shape: " << shape(a.tod.size()) << "}\n"
        << "  intervals: {file: intervals.npy, dtype: <i8, shape: " << shape(a.k, 2) << "}\n"
        << "  ninv_rows: {file: ninv_rows.npy, dtype: <f8, shape: " << shape(a.k, kLambda + 1) << "}\n";
  }

  // Runs the import; expects the exit status and the message. Status 4: the
  // run failed and is recorded as such (reason error, the message as its
  // detail); status 2: refused before any run, no table.
  void expect_failure(int status, const std::string& message) {
    const auto r = mapmaker({"run", "imp.yaml", "--out", "out"}, dir_);
    EXPECT_EQ(r.status, status) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    if (status != 4) {
      EXPECT_FALSE(fs::exists(dir_ / "out" / "runs.tsv"));
      return;
    }
    const auto rows = mm::test::read_tsv(dir_ / "out" / "runs.tsv");
    ASSERT_EQ(rows.size(), 2u);
    const auto col = [&](const char* name) {
      return static_cast<std::size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
    };
    EXPECT_EQ(rows[1][col("reason")], "error");
    EXPECT_NE(rows[1][col("detail")].find(message), std::string::npos) << rows[1][col("detail")];
  }

};

TEST_F(BadData, TheUnchangedProblemSolves) {
  write(Arrays());
  const auto r = mapmaker({"run", "imp.yaml", "--out", "out"}, dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("converged"), std::string::npos) << r.output;
}

// A manifest's lambda_t of 2147483647 was said as "expected [k, -2147483648]"
// (issue 31): the width it asks for is said as it is.
TEST_F(BadData, TheLargestLambdaTIsSaidWithoutWrappingAround) {
  write(Arrays());
  const fs::path m = dir_ / "in" / "manifest.yaml";
  std::string text = mm::test::slurp(m);
  const std::string from = "lambda_t: " + std::to_string(kLambda);
  text.replace(text.find(from), from.size(), "lambda_t: 2147483647");
  std::ofstream(m) << text;
  const auto r = mapmaker({"run", "imp.yaml", "--out", "out"}, dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find(", 2147483648] (intervals has"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("-2147483648"), std::string::npos) << r.output;
}

TEST_F(BadData, ANanInTheTodNamesItsIntervalAndSample) {
  Arrays a;
  a.tod[700] = std::nan("");
  write(a);
  expect_failure(4, "input in: tod is nan at sample 700 (interval 1, its sample 100)");
}

// An imported N⁻¹ diagonal whose square overflows the inner products is
// refused as a simulated one is (validate_problem.hpp, ninv_row_problem).
TEST_F(BadData, AnNinvDiagonalBeyondTheInnerProductsRangeIsRefused) {
  Arrays a;
  a.rows[0] = 1e200;
  write(a);
  expect_failure(4, "interval 0: N⁻¹ diagonal c_0 = 1e+200 is outside [1e-150, 1e150]");
}

// A finite 1e308 was blamed on "the data or N⁻¹" after a failed solve (issue 31).
TEST_F(BadData, AFiniteButHugeTodSampleIsNamed) {
  Arrays a;
  a.tod[701] = 1e308;
  write(a);
  expect_failure(4, "input in: tod is 1e+308 at sample 701 (interval 1, its sample 101): beyond 1e150");
}

TEST_F(BadData, AnInfiniteWeightNamesItsStokesIntervalAndSample) {
  Arrays a;
  a.weights[3 * 5 + 2] = std::numeric_limits<double>::infinity();
  write(a);
  expect_failure(4, "pointing weight U (sin 2ψ) is inf at sample 5 (interval 0, its sample 5)");
}

TEST_F(BadData, AnIWeightOtherThanOneIsRefused) {
  Arrays a;
  a.weights[3 * 601] = 0.5;
  write(a);
  expect_failure(4, "pointing weight I is 0.5 at sample 601 (interval 1, its sample 1)");
  // One part in 10¹²: printed so that it does not read as 1 (issue 31).
  a.weights[3 * 601] = 1 + 1e-12;
  write(a);
  expect_failure(4, "pointing weight I is 1.000000000001");
}

TEST_F(BadData, AnIntervalShorterThanTheNoiseBandNamesItsLengthAndLambda) {
  Arrays a;
  a.intervals = {0, 1190, 1190, 1200};  // interval 1: 10 samples, its row 17 lags
  write(a);
  expect_failure(4, "interval 1 has 10 samples, shorter than its N⁻¹ band of 17 lags (lambda_t = 16)");
}

TEST_F(BadData, IntervalsThatDoNotTileTheSamplesAreRefused) {
  Arrays a;
  a.intervals = {0, 600, 601, 1200};
  write(a);
  expect_failure(4, "intervals row 1 is [601, 1200)");
  // An empty interval tiles, but has no noise model: it was "inverse_noise_row: empty interval" (issue 31).
  a.intervals = {0, 1200, 1200, 1200};
  write(a);
  expect_failure(4, "intervals row 1 is [1200, 1200), empty: a stationary interval needs at least one sample");
}

TEST_F(BadData, APixelOutsideTheMapNamesTheSampleAndValue) {
  Arrays a;
  a.pixels[42] = 192;
  write(a);
  expect_failure(4, "sample 42 (interval 0, its sample 42) has pixel 192, outside the map: [0, 192) at nside 4");
}

TEST_F(BadData, AnEmptyObservationIsRefused) {
  Arrays a;
  a.pixels.clear();
  a.weights.clear();
  a.tod.clear();
  a.intervals.clear();
  a.rows.clear();
  a.n = a.k = 0;
  write(a);
  expect_failure(4, "input in: no samples: nothing to solve for");
}

TEST_F(BadData, NoPixelLeftAfterTheRcondExclusionIsRefused) {
  Arrays a;
  for (std::size_t t = 0; t < a.n; ++t) {  // one angle only: Q and U are not separable anywhere
    a.weights[3 * t + 1] = 1.0;
    a.weights[3 * t + 2] = 0.0;
  }
  write(a);
  expect_failure(4, "no pixel left to solve for: all 192 observed pixels have rcond below solver.rcond_threshold = 0.001");
}

TEST_F(BadData, ArraysOfMismatchedLengthsAreNamedWithTheirLengths) {
  Arrays a;
  a.tod.pop_back();
  write(a);
  expect_failure(2, "in/manifest.yaml: arrays.tod: tod has shape [1199], pixels has 1200 samples");
  const auto c = mapmaker({"check", "imp.yaml"}, dir_);  // found before any work
  EXPECT_EQ(c.status, 2);
  Arrays b;
  b.weights.resize(3 * 1100);
  write(b);
  expect_failure(2, "arrays.weights: weights has shape [1100, 3], expected [1200, 3]");
}

TEST_F(BadData, AnUnsupportedArrayFileIsNamedWithTheReason) {
  Arrays a;
  write(a);
  // The same bytes declared big-endian: the header says '>f8'.
  std::string bytes;
  {
    std::ifstream in(dir_ / "in" / "tod.npy", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes.replace(bytes.find("'<f8'"), 5, "'>f8'");
  std::ofstream(dir_ / "in" / "tod.npy", std::ios::binary) << bytes;
  expect_failure(2, "arrays.tod.file: in/tod.npy: dtype '>f8' is big-endian");
  // A manifest that disagrees with the file's dtype.
  write(a, "<i8");
  expect_failure(2, "arrays.tod.dtype: manifest says \"<i8\", tod.npy holds <f8");
}

}  // namespace

namespace {

TEST_F(BadData, QUWeightsLongerThanAPolariserCanGiveAreRefused) {
  Arrays a;
  a.weights[3 * 10 + 1] = 2.0;  // a Q weight of 2 (sample 10 has ψ = 90°: U is sin 180°)
  write(a);
  expect_failure(4, "at sample 10 (interval 0, its sample 10) have Q² + U² = 4 > 1");
}

TEST_F(BadData, ANanInTheInputSkyNamesItsStokesAndHealpixPixel) {
  Arrays a;
  write(a);
  std::vector<double> sky(12 * kNside * kNside * 3, 0.0);
  sky[3 * 17 + 2] = std::nan("");
  write_npy((dir_ / "in" / "sky.npy").string(), std::span<const double>(sky), {sky.size() / 3, 3});
  std::ofstream(dir_ / "in" / "manifest.yaml", std::ios::app)
      << "  sky: {file: sky.npy, dtype: <f8, shape: [" << sky.size() / 3 << ", 3]}\n";
  expect_failure(4, "the input sky's U is nan at HEALPix pixel 17 (RING, nside 4)");
}

TEST_F(BadData, AnFftWisdomPathThatIsNotWisdomIsNeverOverwritten) {
  write(Arrays());
  std::ofstream(dir_ / "notes.txt") << "my notes\n";
  fs::create_directory(dir_ / "wdir");
  for (const auto& [path, message] :
       {std::pair{std::string("notes.txt"), std::string("notes.txt is not FFTW wisdom: refusing to overwrite it")},
        std::pair{std::string("wdir"), std::string("wdir is not a regular file")}}) {
    const auto r = mapmaker({"run", "imp.yaml", "--out", "out_" + path, "--set", "solver.fft_planning=measure",
                             "--set", "solver.fft_wisdom=" + path},
                            dir_);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("solver.fft_wisdom: " + message), std::string::npos) << r.output;
  }
  EXPECT_EQ(mm::test::slurp(dir_ / "notes.txt"), "my notes\n");
  // A real wisdom file is read and rewritten.
  const auto ok = mapmaker({"run", "imp.yaml", "--out", "w1", "--set", "solver.fft_planning=measure", "--set",
                            "solver.fft_wisdom=w.dat"},
                           dir_);
  ASSERT_EQ(ok.status, 0) << ok.output;
  const auto again = mapmaker({"run", "imp.yaml", "--out", "w2", "--set", "solver.fft_planning=measure", "--set",
                               "solver.fft_wisdom=w.dat"},
                              dir_);
  EXPECT_EQ(again.status, 0) << again.output;
}

}  // namespace

namespace {

// An import checks its share block by block as it reads it: the sample a
// message names is the share's (and the whole's), not the block's.
TEST(BlockChecks, NameTheSampleOfTheShareNotOfTheBlock) {
  const std::vector<std::size_t> begin{0, 70000, 140000};
  const mm::exp::SampleOrigin where{"input in", 2, 1000};  // the share starts at interval 2, sample 1000
  auto message = [](auto&& check) {
    try {
      check();
    } catch (const mm::exp::DataError& e) {
      return std::string(e.what());
    }
    return std::string("no DataError");
  };
  EXPECT_NE(message([&] { mm::exp::validate_pixels(std::vector<int64_t>{0, 200}, 4, begin, where, 70000); })
                .find("input in: sample 71001 (interval 3, its sample 1) has pixel 200"),
            std::string::npos);
  EXPECT_NE(message([&] {
              mm::exp::qu_weights_from_rows(std::vector<double>{1, 0, 0, 0.5, 0, 0}, 3, begin, where, 69999);
            }).find("pointing weight I is 0.5 at sample 71000 (interval 3, its sample 0)"),
            std::string::npos);
  EXPECT_NE(message([&] { mm::exp::validate_samples({}, std::vector<double>{0.6, 0.9}, begin, where, 5); })
                .find("at sample 1005 (interval 2, its sample 5) have Q² + U² = 1.17 > 1"),
            std::string::npos);
  // The pairs of a block, in the block's order.
  EXPECT_EQ(mm::exp::qu_weights_from_rows(std::vector<double>{1, 0.5, -0.5, 1, 0.25, 0}, 3, begin, where, 300),
            (std::vector<double>{0.5, -0.5, 0.25, 0}));
}

}  // namespace
