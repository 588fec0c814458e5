#include "experiments/spec/knee_frequencies.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "experiments/run/simulated_share.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"

namespace mm::exp {
namespace {

RunSpec first_run(const std::string& text) {
  return parse_experiment(YAML::Load(text), "t.yaml", MAPMAKER_SOURCE_ROOT).runs.at(0);
}

// The knee frequencies of every interval of the run, as the simulation gives them out.
std::vector<double> fknees(const RunSpec& run, std::size_t intervals) {
  std::vector<double> out;
  for (const auto& np : noise_models(run, 0, intervals)) out.push_back(np.fknee_hz);
  return out;
}

const std::string kSlowCircles =
    "name: x\nscan: {type: small_circles, polariser: slow, circles: {count: 2, interval_per_circle: true}}\n";

// Two circles, four repetitions: intervals are (repetition, circle) passes,
// repetition-major. By interval the list's value follows the circle only, so
// each circle keeps one f_knee through its repetitions.
TEST(KneeFrequencies, ByIntervalTheSlowPolarisersRepetitionsOfACircleShareOneKnee) {
  const RunSpec run = first_run(kSlowCircles + "noise: {fknee_hz: [0.5, 1.0]}\n");
  EXPECT_EQ(fknees(run, 8), (std::vector<double>{0.5, 1.0, 0.5, 1.0, 0.5, 1.0, 0.5, 1.0}));
}

// The paper's slow polariser (section 5.1): each circle's four scans take
// alternating knee frequencies, and circles alternate as well.
TEST(KneeFrequencies, ByCircleAndRepetitionEachRepetitionOfACircleAlternates) {
  const RunSpec run = first_run(kSlowCircles + "noise: {fknee_hz: [0.5, 1.0], fknee_cycle: circle_and_repetition}\n");
  EXPECT_EQ(fknees(run, 8), (std::vector<double>{0.5, 1.0, 1.0, 0.5, 0.5, 1.0, 1.0, 0.5}));
  // Three values, two circles: (c + r) mod 3.
  const RunSpec three =
      first_run(kSlowCircles + "noise: {fknee_hz: [1, 2, 3], fknee_cycle: circle_and_repetition}\n");
  EXPECT_EQ(fknees(three, 8), (std::vector<double>{1, 2, 2, 3, 3, 1, 1, 2}));
}

TEST(KneeFrequencies, WithoutRepetitionsBothCyclesAgree) {
  const std::string fast =
      "name: x\nscan: {type: big_circles, polariser: fast, circles: {count: 5, interval_per_circle: true}}\n"
      "noise: {fknee_hz: [0.5, 1.0, 2.0]";
  EXPECT_EQ(fknees(first_run(fast + "}\n"), 5), fknees(first_run(fast + ", fknee_cycle: circle_and_repetition}\n"), 5));
  EXPECT_EQ(fknees(first_run(fast + "}\n"), 5), (std::vector<double>{0.5, 1.0, 2.0, 0.5, 1.0}));
}

TEST(KneeFrequencies, AnUnknownCycleIsNamedWithTheAllowedValues) {
  try {
    first_run("name: x\nnoise: {fknee_cycle: repetition}\n");
    FAIL() << "accepted";
  } catch (const SpecError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("noise.fknee_cycle"), std::string::npos) << m;
    EXPECT_NE(m.find("circle_and_repetition"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace mm::exp
