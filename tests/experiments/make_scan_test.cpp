// A scan with several detectors (scan.detectors): each detector's scan of
// the pattern, one after another, with its own noise; its shares and sizes.
#include "experiments/run/make_scan.hpp"

#include <gtest/gtest.h>

#include <string>
#include <unordered_set>

#include "experiments/run/simulated_share.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"
#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"

namespace mm::exp {
namespace {

RunSpec run_of(const std::string& scan, const std::string& noise = "{fknee_hz: [0.5, 1.0, 2.0]}") {
  return parse_experiment(YAML::Load("name: x\nscan: " + scan + "\nnoise: " + noise + "\n"), "t.yaml",
                          MAPMAKER_SOURCE_ROOT)
      .runs[0];
}

const std::string kGridPair =
    "{type: grid, polariser: medium, nside: 64, grid: {patch_deg: 10, lines: 16, passes: 2}, detectors: "
    "[{offset_deg: [0.5, 0]}, {offset_deg: [-0.5, 0.25], psi_deg: 45, sigma2_k2: 2.0e-9, fknee_hz: 0.2}]}";

TEST(MakeScan, SeveralDetectorsAreEachDetectorsScanOneAfterTheOther) {
  const RunSpec run = run_of(kGridPair);
  ASSERT_EQ(run.scan.detectors.size(), 2u);
  const sim::Scan whole = make_scan(run.scan);
  const sim::Scan first = sim::grid_scan(run.scan.grid, run.scan.polariser, run.scan.detectors[0].pointing);
  const sim::Scan second = sim::grid_scan(run.scan.grid, run.scan.polariser, run.scan.detectors[1].pointing);
  const std::size_t n = first.n_samples();
  ASSERT_EQ(whole.n_samples(), 2 * n);
  EXPECT_EQ(whole.interval_begin, (std::vector<std::size_t>{0, n, 2 * n}));
  EXPECT_EQ(std::vector<int64_t>(whole.pixels.begin(), whole.pixels.begin() + static_cast<long>(n)), first.pixels);
  EXPECT_EQ(std::vector<int64_t>(whole.pixels.begin() + static_cast<long>(n), whole.pixels.end()), second.pixels);
  EXPECT_EQ(std::vector<double>(whole.psi_rad.begin() + static_cast<long>(n), whole.psi_rad.end()), second.psi_rad);
  EXPECT_NE(first.pixels, second.pixels);
  const sim::ScanSize size = scan_size(run.scan);
  EXPECT_EQ(size.samples, 2 * n);
  EXPECT_EQ(size.intervals, 2u);
  // The estimate is for memory, not exact: within 2× of the pixels seen.
  const std::size_t seen = std::unordered_set<int64_t>(whole.pixels.begin(), whole.pixels.end()).size();
  EXPECT_GT(static_cast<double>(size.pixels_estimate), 0.5 * static_cast<double>(seen));
  EXPECT_LT(static_cast<double>(size.pixels_estimate), 2.0 * static_cast<double>(seen));
}

TEST(MakeScan, EachProcessHoldsWholeIntervalsOfTheDetectorsInOrder) {
  const std::string circles =
      "{type: big_circles, nside: 32, circles: {count: 3, revolutions: 1, samples_per_revolution: 4000}, "
      "detectors: [{}, {offset_deg: [0, 1]}]}";
  for (const std::string& scan : {kGridPair, circles}) {
    const RunSpec run = run_of(scan);
    const sim::Scan whole = make_scan(run.scan);
    for (int size : {2, 3, 4}) {
      std::vector<int64_t> joined;
      std::size_t next_interval = 0;
      for (int rank = 0; rank < size; ++rank) {
        const sim::Scan share = make_scan_share(run.scan, rank, size);
        EXPECT_EQ(share.first_interval, next_interval) << scan << " " << rank << "/" << size;
        EXPECT_EQ(share_samples(run.scan, rank, size), share.n_samples());
        EXPECT_EQ(share_first_sample(run.scan, rank, size), joined.size());
        next_interval += share.n_intervals();
        joined.insert(joined.end(), share.pixels.begin(), share.pixels.end());
      }
      EXPECT_EQ(next_interval, whole.n_intervals());
      EXPECT_EQ(joined, whole.pixels) << scan << " on " << size;
    }
  }
}

TEST(MakeScan, EachDetectorTakesItsOwnNoiseAndCyclesTheKneeListAsThePatternDoes) {
  const std::string circles =
      "{type: big_circles, nside: 32, circles: {count: 3, revolutions: 1, samples_per_revolution: 4000}, "
      "detectors: [{}, {sigma2_k2: 3.0e-9, alpha: 1.5, fmin_hz: 0.01}, {fknee_hz: 0.05}]}";
  const RunSpec run = run_of(circles, "{sigma2_k2: 1.0e-9, fknee_hz: [0.5, 1.0]}");
  EXPECT_EQ(pattern_intervals(run.scan), 3u);
  const auto noise = noise_models(run, 0, 9);
  const double fknee[] = {0.5, 1.0, 0.5};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(detector_of_interval(run.scan, i), 0u);
    EXPECT_EQ(detector_of_interval(run.scan, 3 + i), 1u);
    EXPECT_EQ(noise[i].sigma2_k2, 1.0e-9);
    EXPECT_EQ(noise[i].fknee_hz, fknee[i]);
    EXPECT_EQ(noise[3 + i].sigma2_k2, 3.0e-9);
    EXPECT_EQ(noise[3 + i].fknee_hz, fknee[i]);
    EXPECT_EQ(noise[3 + i].alpha, 1.5);
    EXPECT_EQ(noise[3 + i].fmin_hz, 0.01);
    EXPECT_EQ(noise[6 + i].sigma2_k2, 1.0e-9);
    EXPECT_EQ(noise[6 + i].fknee_hz, 0.05);
    EXPECT_EQ(noise[6 + i].alpha, 2.0);
  }
}

TEST(MakeScan, DetectorEntriesAreCheckedByKey) {
  auto error_of = [](const std::string& detectors) {
    try {
      run_of("{detectors: " + detectors + "}");
    } catch (const SpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("[{offset_deg: [0, 20]}]").find("scan.detectors[0].offset_deg: each offset must be within"),
            std::string::npos);
  EXPECT_NE(error_of("[{}, {offset_deg: [1]}]").find("scan.detectors[1].offset_deg: expected [x, y]"), std::string::npos);
  EXPECT_NE(error_of("[{}, {sigma2: 1}]").find("scan.detectors[1].sigma2: unknown key"), std::string::npos);
  EXPECT_NE(error_of("[{sigma2_k2: -1}]").find("scan.detectors[0].sigma2_k2: must be > 0"), std::string::npos);
  EXPECT_NE(error_of("[]").find("scan.detectors: expected a non-empty list"), std::string::npos);
  EXPECT_NE(error_of("{a: 1}").find("scan.detectors: expected a non-empty list"), std::string::npos);
}

}  // namespace
}  // namespace mm::exp
