#include "experiments/run/run_data.hpp"

#include "experiments/run/map_products.hpp"

#include <algorithm>
#include <chrono>

#include "experiments/io/problem_import.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/run/simulated_share.hpp"
#include "sim/observation.hpp"
#include "solver/clock.hpp"

namespace mm::exp {

namespace {

// A run on imported data: one TOD, one right-hand side.
RunData prepare_imported_run(const RunSpec& run, const Communicator& comm, MemoryPhases* phases) {
  RunData data;
  const auto t_read = std::chrono::steady_clock::now();
  validate_not_empty(run.input.samples, {"input " + run.input.dir});
  // A block of a file can fail on one process only: all of them stop alike.
  decltype(read_input_share(run.input, 0, 1)) share;
  all_fail_alike(comm, [&] {
    share = read_input_share(run.input, comm.rank(), comm.size());
    if (!run.input.noise_models.empty()) {
      // N⁻¹ from the fitted models (input.noise_fit), at the run's λ_T.
      TimeDomain& td = share->td;
      const std::size_t first = td.origin.first_interval;
      const std::vector<sim::NoiseParams> models(run.input.noise_models.begin() + static_cast<long>(first),
                                                 run.input.noise_models.begin() +
                                                     static_cast<long>(first + td.interval_begin.size() - 1));
      td.ninv_rows = inverse_noise_rows(td.interval_begin, models, run.solver, first);
      td.lambda_t = static_cast<std::size_t>(run.solver.lambda_t);
    }
  });
  data.samples = share->total_samples;
  data.intervals = share->total_intervals;
  data.sim_s = seconds_since(t_read);
  if (phases) phases->end_phase("read");
  const auto t_setup = std::chrono::steady_clock::now();
  data.pb = assemble_problem(std::move(share->td), run.solver, comm);
  data.pb.total_intervals = data.intervals;
  data.bs.push_back(data.pb.b);
  data.binned_bs.push_back(data.pb.binned_b);
  data.operators_s = seconds_since(t_setup);
  if (phases) phases->end_phase("operators");
  return data;
}

}  // namespace

sim::Observation simulate_observation(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm) {
  const int n_stokes = run.scan.polariser == sim::Polariser::none ? 1 : 3;
  // Each process generates only its share of the intervals (balanced by
  // samples); the noise of an interval is keyed by its index in the whole
  // scan, so the data do not depend on the split.
  sim::Scan scan = make_scan_share(run.scan, comm.rank(), comm.size());
  sim::flag_pixels(run.scan.flags, run.seed, share_first_sample(run.scan, comm.rank(), comm.size()), scan.pixels);
  std::vector<sim::NoiseParams> noises = noise_models(run, scan.first_interval, scan.n_intervals());
  return sim::observe(std::move(scan), sky, std::move(noises), n_stokes,
                      sim::TodOptions{run.seed, run.noise.realisation, run.sky.enabled, run.noise.enabled,
                                      run.scan.flags.glitch_k});
}

RunData prepare_run(const RunSpec& run, const sim::SkyMaps& sky, const Communicator& comm, bool with_prior,
                    MemoryPhases* phases, const std::function<void()>& sky_used, SkyHolders holders,
                    const std::vector<bool>& solved) {
  if (run.input.enabled()) return prepare_imported_run(run, comm, phases);
  RunData data;
  const auto t_sim = std::chrono::steady_clock::now();
  const sim::ScanSize whole = scan_size(run.scan);
  data.samples = whole.samples;
  data.intervals = whole.intervals;
  validate_not_empty(data.samples, {});
  // The scan streamed into P and the TOD: its pixels and angles are never held whole.
  SimulatedShare share = simulate_share(run, sky, comm, phases, sky_used, holders);
  data.sim_s = seconds_since(t_sim);

  const auto t_setup = std::chrono::steady_clock::now();
  TimeDomain td;
  const std::size_t first_sample = share_first_sample(run.scan, comm.rank(), comm.size());
  td.origin = {"simulated data", share.scan.first_interval, first_sample};
  td.nside = share.scan.nside;
  td.n_stokes = share.n_stokes;
  td.pointing = std::move(share.pointing);
  td.tod = share.tod;
  td.interval_begin = share.scan.interval_begin;
  // A row the solver cannot use is found on the processes holding its
  // interval only: every process fails the run alike (exit 4 as on one
  // process, not an MPI_Abort from the one that met it).
  all_fail_alike(comm, [&] {
    td.ninv_rows = inverse_noise_rows(share.scan.interval_begin, share.noise, run.solver, share.scan.first_interval);
  });
  td.lambda_t = static_cast<std::size_t>(run.solver.lambda_t);
  data.pb = assemble_problem(std::move(td), run.solver, comm);
  Problem& pb = data.pb;
  pb.total_intervals = data.intervals;
  data.truth = input_at(share, pb.domain->sky_pixels());
  std::vector<double>().swap(share.sky_at_pixels);
  // Every right-hand side from one TOD buffer: take a realisation out, put the
  // next one solved in (the TOD's last bits then depend on which came before:
  // a share of the series differs from the whole series by round-off only).
  data.bs.push_back(pb.b);
  data.binned_bs.push_back(pb.binned_b);
  const auto& begin = share.scan.interval_begin;
  const int threads = std::max(1, run.solver.threads);  // the draws' (same bits for any count)
  uint64_t in_tod = run.noise.realisation;
  for (int k = 1; k < run.noise.realisations; ++k) {
    data.bs.emplace_back();
    data.binned_bs.emplace_back();
    if (!solved.empty() && !solved[static_cast<std::size_t>(k)]) continue;
    const uint64_t r = run.noise.realisation + static_cast<uint64_t>(k);
    if (run.noise.enabled) {
      sim::add_noise(share.tod, begin, share.scan.first_interval, share.noise, run.seed, in_tod, -1.0, threads);
      sim::add_noise(share.tod, begin, share.scan.first_interval, share.noise, run.seed, r, +1.0, threads);
    }
    in_tod = r;
    data.bs.back().resize(pb.domain->size());
    pb.a->rhs(share.tod, data.bs.back());
    data.binned_bs.back() = binned_rhs(pb, share.tod);
  }
  if (with_prior) {
    // The prior's noise-only TOD takes the signal's buffer: it is not needed again.
    std::fill(share.tod.begin(), share.tod.end(), 0.0);
    sim::add_noise(share.tod, begin, share.scan.first_interval, share.noise, run.seed,
                   kPriorRealisation + run.noise.realisation, 1.0, threads);
    data.prior_b.resize(pb.domain->size());
    pb.a->rhs(share.tod, data.prior_b);
  }
  std::vector<double>().swap(share.tod);
  data.operators_s = seconds_since(t_setup);
  if (phases) phases->end_phase("operators");
  return data;
}

}  // namespace mm::exp
