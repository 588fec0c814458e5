#include "experiments/run/run_data.hpp"

#include <chrono>
#include <optional>

#include "experiments/io/problem_import.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "sim/observation.hpp"
#include "solver/clock.hpp"

namespace mm::exp {

namespace {

// A run on imported data: one TOD, one right-hand side.
RunData prepare_imported_run(const RunSpec& run, const Communicator& comm) {
  RunData data;
  const auto t_read = std::chrono::steady_clock::now();
  validate_not_empty(run.input.samples, {"input " + run.input.dir});
  // A block of a file can fail on one process only: all of them stop alike.
  decltype(read_input_share(run.input, 0, 1)) share;
  all_fail_alike(comm, [&] { share = read_input_share(run.input, comm.rank(), comm.size()); });
  data.samples = share->total_samples;
  data.intervals = share->total_intervals;
  data.sim_s = seconds_since(t_read);
  const auto t_setup = std::chrono::steady_clock::now();
  data.pb = assemble_problem(std::move(share->td), run.solver, comm);
  data.pb.total_intervals = data.intervals;
  data.bs.push_back(data.pb.b);
  data.operators_s = seconds_since(t_setup);
  return data;
}

}  // namespace

sim::Observation simulate_observation(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm) {
  const int n_stokes = run.scan.polariser == sim::Polariser::none ? 1 : 3;
  // Each process generates only its share of the intervals (balanced by
  // samples); the noise of an interval is keyed by its index in the whole
  // scan, so the data do not depend on the split.
  sim::Scan scan = make_scan_share(run.scan, comm.rank(), comm.size());
  std::vector<sim::NoiseParams> noises;
  for (std::size_t j = 0; j < scan.n_intervals(); ++j)
    noises.push_back({run.noise.sigma2_k2,
                      run.noise.fknee_list[(scan.first_interval + j) % run.noise.fknee_list.size()],
                      run.scan.sample_rate_hz});
  return sim::observe(std::move(scan), sky, std::move(noises), n_stokes,
                      sim::TodOptions{run.seed, run.noise.realisation, run.sky.enabled, run.noise.enabled});
}

RunData prepare_run(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm, bool with_prior) {
  if (run.input.enabled()) return prepare_imported_run(run, comm);
  RunData data;
  const auto t_sim = std::chrono::steady_clock::now();
  const sim::ScanSize whole = scan_size(run.scan);
  data.samples = whole.samples;
  data.intervals = whole.intervals;
  validate_not_empty(data.samples, {});
  std::optional<sim::Observation> obs = simulate_observation(run, sky, comm);
  data.sim_s = seconds_since(t_sim);

  const auto t_setup = std::chrono::steady_clock::now();
  // The intervals of a simulated scan are of equal length (make_scan.hpp).
  const std::size_t first_sample = obs->scan.first_interval * (whole.samples / std::max<std::size_t>(1, whole.intervals));
  data.pb = assemble_problem(simulated_time_domain(*obs, run.solver, first_sample), run.solver, comm);
  Problem& pb = data.pb;
  pb.total_intervals = data.intervals;
  // P holds the weights now: the angles (8 B a sample) go before the further
  // right-hand sides and the prior's TOD are made.
  std::vector<double>().swap(obs->scan.psi_rad);
  // Every right-hand side from one TOD buffer: take a realisation out, put the next in.
  data.bs.push_back(pb.b);
  for (int k = 1; k < run.noise.realisations; ++k) {
    const uint64_t r = run.noise.realisation + static_cast<uint64_t>(k);
    if (run.noise.enabled) {
      sim::add_noise(obs->tod, obs->scan, obs->noise, run.seed, r - 1, -1.0);
      sim::add_noise(obs->tod, obs->scan, obs->noise, run.seed, r, +1.0);
    }
    data.bs.emplace_back(pb.domain->size());
    pb.a->rhs(obs->tod, data.bs.back());
  }
  if (with_prior) {
    std::vector<double> prior_tod(obs->scan.n_samples(), 0.0);
    sim::add_noise(prior_tod, obs->scan, obs->noise, run.seed, kPriorRealisation + run.noise.realisation);
    data.prior_b.resize(pb.domain->size());
    pb.a->rhs(prior_tod, data.prior_b);
  }
  obs.reset();
  data.operators_s = seconds_since(t_setup);
  return data;
}

}  // namespace mm::exp
