// The streamed simulation (simulated_share.hpp) against the held one: the
// pointing P and the TOD it makes block by block are bit for bit those of
// simulate_observation's observation turned into P by Pointing::build, for
// every scan type and schedule, and for any process's share.
#include "experiments/run/simulated_share.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "experiments/run/run_data.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "tests/solver/same_pointing.hpp"

namespace mm::exp {
namespace {

// Process `rank` of `size`: the share functions read only these two.
class ShareOf final : public Communicator {
 public:
  ShareOf(int rank, int size) : rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int ranks_on_this_node() const override { return size_; }
  void allreduce_sum(std::span<double>) const override {}
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override {
    return std::vector<int64_t>(local.begin(), local.end());
  }
  // Not used by these tests: a call is a failure, not a silent no-op.
  void broadcast(std::span<double>, int) const override { throw std::logic_error("broadcast not expected"); }
  void broadcast(std::span<int64_t>, int) const override { throw std::logic_error("broadcast not expected"); }
  void abort(int) const override {}

 private:
  int rank_, size_;
};

RunSpec run_of(const std::string& scan) {
  const auto spec = parse_experiment(YAML::Load("name: x\nseed: 7\nscan: " + scan +
                                                "\nnoise: {fknee_hz: [0.5, 1.0, 2.0]}\nsky: {enabled: true}\n"),
                                     "t.yaml", MAPMAKER_SOURCE_ROOT);
  return spec.runs[0];
}

// A sky at the scan's nside with distinct values in every pixel (the CMB's
// synthesis is tested elsewhere; here only the signal formula is).
sim::SkyMaps sky_at(int nside) {
  sim::SkyMaps s;
  s.nside = nside;
  for (int p = 0; p < 12 * nside * nside; ++p) {
    s.i.push_back(1e-4 * std::sin(0.01 * p));
    s.q.push_back(1e-5 * std::cos(0.03 * p));
    s.u.push_back(1e-5 * std::sin(0.07 * p + 1));
  }
  return s;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_share_is_the_observation(const std::string& scan, int rank, int size) {
  SCOPED_TRACE(scan + ", process " + std::to_string(rank) + " of " + std::to_string(size));
  const RunSpec run = run_of(scan);
  const sim::SkyMaps sky = sky_at(run.scan.nside);
  const ShareOf comm(rank, size);
  const SimulatedShare got = simulate_share(run, sky, comm);
  const sim::Observation want = simulate_observation(run, sky, comm);
  const Pointing p = Pointing::build(want.scan.pixels, want.scan.psi_rad, want.n_stokes,
                                     12ll * run.scan.nside * run.scan.nside);

  EXPECT_EQ(got.scan.first_interval, want.scan.first_interval);
  EXPECT_EQ(got.scan.interval_begin, want.scan.interval_begin);
  EXPECT_EQ(got.n_stokes, want.n_stokes);
  ASSERT_EQ(got.noise.size(), want.noise.size());
  for (std::size_t j = 0; j < got.noise.size(); ++j) {
    EXPECT_EQ(got.noise[j].fknee_hz, want.noise[j].fknee_hz);
    EXPECT_EQ(got.noise[j].sigma2_k2, want.noise[j].sigma2_k2);
    EXPECT_EQ(got.noise[j].alpha, want.noise[j].alpha);
  }
  ASSERT_EQ(got.tod.size(), want.tod.size());
  for (std::size_t t = 0; t < got.tod.size(); ++t)
    ASSERT_TRUE(same_bits(got.tod[t], want.tod[t])) << "sample " << t << ": " << got.tod[t] << " " << want.tod[t];
  test::expect_same_pointing(*got.pointing, p);
}

// Several blocks of 65,536 samples in every share, and shares that split
// the circles between processes, or leave a process without any (the grid's
// single interval on 2 processes).
TEST(SimulatedShare, IsBitForBitTheHeldObservationsPointingAndTod) {
  const std::string grid = "{type: grid, polariser: fast, nside: 64, grid: {patch_deg: 10, lines: 64, passes: 4}}";
  const std::string circles =
      "{type: small_circles, polariser: medium, nside: 64, circles: {count: 6, revolutions: 3, "
      "samples_per_revolution: 30000}}";
  const std::string slow =
      "{type: big_circles, polariser: slow, nside: 32, circles: {count: 5, revolutions: 2, "
      "samples_per_revolution: 20000}}";
  const std::string intensity =
      "{type: big_circles, polariser: none, nside: 32, circles: {count: 4, revolutions: 2, "
      "samples_per_revolution: 9000}}";
  // Focal planes: the grid's detectors one per interval, shared out whole;
  // circles' detectors each several intervals, split across processes.
  const std::string grid_pair =
      "{type: grid, polariser: fixed, nside: 64, grid: {patch_deg: 10, lines: 32, passes: 2}, detectors: "
      "[{offset_deg: [0.5, 0], psi_deg: 0}, {offset_deg: [-0.5, 0.2], psi_deg: 45, sigma2_k2: 2.0e-9}]}";
  const std::string focal_circles =
      "{type: big_circles, polariser: medium, nside: 32, circles: {count: 3, revolutions: 2, "
      "samples_per_revolution: 20000}, detectors: [{}, {offset_deg: [0, 1]}, {offset_deg: [1, 0], fknee_hz: 0.1}]}";
  for (const auto& scan : {grid, circles, slow, intensity, grid_pair, focal_circles})
    for (const auto& [rank, size] : {std::pair{0, 1}, {0, 2}, {1, 2}, {2, 3}}) expect_share_is_the_observation(scan, rank, size);
}

}  // namespace
}  // namespace mm::exp
