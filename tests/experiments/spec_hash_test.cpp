#include "experiments/spec/spec_hash.hpp"

#include <gtest/gtest.h>

#include <set>

#include "experiments/spec/parse_spec.hpp"

namespace mm::exp {
namespace {

ExperimentSpec parse(const std::string& text) {
  return parse_experiment(YAML::Load(text), "t.yaml", MAPMAKER_SOURCE_ROOT);
}

const char* kSweep = "name: x\nsky: {enabled: false}\nsweep:\n  noise.fknee_hz: [0.5, 1.0]\n  solver.lambda_t: [64, 128]\n";

TEST(SpecHash, IsSixteenHexDigitsAndDiffersBetweenSweepPoints) {
  const auto s = parse(kSweep);
  ASSERT_EQ(s.runs.size(), 4u);
  std::set<std::string> seen;
  for (const auto& r : s.runs) {
    const std::string h = spec_hash(r, s.output);
    EXPECT_EQ(h.size(), 16u);
    EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos) << h;
    seen.insert(h);
  }
  EXPECT_EQ(seen.size(), 4u);
}

TEST(SpecHash, DoesNotDependOnThePlaceInTheSweepOrItsWording) {
  const auto a = parse(kSweep);
  // The same points, axes in the other order: other indices and labels.
  const auto b = parse("name: y\nsky: {enabled: false}\nsweep:\n  solver.lambda_t: [128, 64]\n"
                       "  noise.fknee_hz: [1.00, 0.50]\n");
  ASSERT_NE(a.runs[0].label, b.runs[3].label);
  EXPECT_EQ(spec_hash(a.runs[0], a.output), spec_hash(b.runs[3], b.output));  // fknee 0.5, λ 64
  // Writing a default out changes nothing either.
  const auto c = parse("name: x\nsky: {enabled: false}\nnoise: {fknee_hz: 0.5}\nsolver: {lambda_t: 64, tolerance: 1e-6}\n");
  EXPECT_EQ(spec_hash(a.runs[0], a.output), spec_hash(c.runs[0], c.output));
}

TEST(SpecHash, ChangesWithEveryKeyThatChangesTheResult) {
  const auto base = parse("name: x\n");
  const std::string h = spec_hash(base.runs[0], base.output);
  for (const char* change : {"seed: 2\n", "solver: {tolerance: 1e-7}\n", "solver: {stagnation_window: 50}\n",
                             "noise: {realisation: 3}\n", "scan: {grid: {lines: 64}}\n", "sky: {fwhm_arcmin: 5}\n",
                             "output: {spectrum_steps: 10}\n", "output: {maps: true}\n",
                             "scan: {detectors: [{psi_deg: 10}]}\n", "scan: {detectors: [{}, {}]}\n",
                             "scan: {detectors: [{offset_deg: [0, 0.1]}]}\n", "scan: {detectors: [{fknee_hz: 0.5}]}\n"}) {
    const auto s = parse(std::string("name: x\n") + change);
    EXPECT_NE(spec_hash(s.runs[0], s.output), h) << change;
  }
  // One detector at the boresight, its noise the noise section's, is the scan
  // without detectors: the hash of a journal written before them holds.
  const auto d = parse("name: x\nscan: {detectors: [{offset_deg: [0, 0], psi_deg: 0}]}\n");
  EXPECT_EQ(spec_hash(d.runs[0], d.output), h);
  // Plots are drawn from the tables: not part of a run's identity. Nor are
  // the threads, where the run ran (a --resume on other cores takes the
  // entries: issue 31).
  const auto p = parse("name: x\noutput: {plots: false}\n");
  EXPECT_EQ(spec_hash(p.runs[0], p.output), h);
  const auto t = parse("name: x\nsolver: {threads: 2}\n");
  EXPECT_EQ(spec_hash(t.runs[0], t.output), h);
}

}  // namespace
}  // namespace mm::exp
