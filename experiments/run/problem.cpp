#include "experiments/run/problem.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>

#include "experiments/run/all_or_none.hpp"
#include "experiments/run/map_products.hpp"

namespace mm::exp {

std::vector<std::vector<double>> inverse_noise_rows(const sim::Observation& obs, const SolverSpec& spec) {
  return inverse_noise_rows(obs.scan.interval_begin, obs.noise, spec, obs.scan.first_interval);
}

namespace {

// A simulated row the solver cannot use (ninv_row_problem) comes from a
// spectrum whose inverse under- or overflows in doubles: named by the noise
// keys that made it, not later as a bad N⁻¹ diagonal or a NaN breakdown.
void check_row(const std::vector<double>& row, const sim::NoiseParams& np, const SolverSpec& spec, std::size_t j) {
  const std::string why = ninv_row_problem(row);
  if (why.empty()) return;
  throw DataError("stationary interval " + std::to_string(j) + ": the inverse noise row is not usable (" + why +
                  ") for noise.fknee_hz = " + message_number(np.fknee_hz) + ", noise.sigma2_k2 = " +
                  message_number(np.sigma2_k2) + " and solver.lambda_t = " + std::to_string(spec.lambda_t) +
                  ": the noise spectrum's inverse under- or overflows in double precision");
}

}  // namespace

std::vector<std::vector<double>> inverse_noise_rows(std::span<const std::size_t> interval_begin,
                                                    const std::vector<sim::NoiseParams>& noise, const SolverSpec& spec,
                                                    std::size_t first_interval) {
  std::vector<std::vector<double>> rows;
  const InverseNoiseRowOptions row_opts{static_cast<std::size_t>(spec.lambda_t), spec.apodize};
  for (std::size_t j = 0; j + 1 < interval_begin.size(); ++j) {
    const sim::NoiseParams np = noise[j];
    rows.push_back(inverse_noise_row([&np](double f) { return np.psd(f); }, np.sample_rate_hz,
                                     interval_begin[j + 1] - interval_begin[j], row_opts));
    check_row(rows.back(), np, spec, first_interval + j);
  }
  return rows;
}

TimeDomain simulated_time_domain(const sim::Observation& obs, const SolverSpec& spec, std::size_t first_sample) {
  TimeDomain td;
  td.origin = {"simulated data", obs.scan.first_interval, first_sample};
  td.nside = obs.scan.nside;
  td.n_stokes = obs.n_stokes;
  td.pixels = obs.scan.pixels;
  if (obs.n_stokes == 3) td.psi_rad = obs.scan.psi_rad;
  td.tod = obs.tod;
  td.interval_begin = obs.scan.interval_begin;
  td.ninv_rows = inverse_noise_rows(obs, spec);
  td.lambda_t = static_cast<std::size_t>(spec.lambda_t);
  return td;
}

namespace {

// A band-limited N⁻¹ row whose sum c_0 + 2 Σ c_k is negative has a negative
// spectrum at f = 0: a long interval's block is then indefinite along slow
// modes, and the I map's large scales are corrupted without any breakdown
// (a fitted α of 2.28 cut to λ_T = 128 raised the I noise 50×, docs/python.md).
// The paper's α = 2 leaves the sum slightly positive. Warned, not refused:
// the solve may still be usable, and the cure (a longer λ_T, apodization) is
// the user's choice.
void warn_if_not_positive_at_zero(const std::vector<std::vector<double>>& rows, const SampleOrigin& where) {
  std::size_t bad = 0, first = 0;
  double worst = 0;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    if (rows[j].empty() || !(rows[j][0] > 0)) continue;  // refused by the validation
    double sum = rows[j][0];
    for (std::size_t k = 1; k < rows[j].size(); ++k) sum += 2 * rows[j][k];
    if (sum >= 0) continue;
    if (bad++ == 0) first = j;
    worst = std::min(worst, sum / rows[j][0]);
  }
  if (bad > 0)
    spdlog::warn("{}: the N⁻¹ rows of {} interval(s) (the first: interval {}) sum to a negative value (down to {:.2g} "
                 "c_0): the band-limited N⁻¹ is not positive at f = 0, which corrupts the I map's large scales; a "
                 "longer solver.lambda_t or solver.apodize cures it (a noise slope above 2, noise.alpha?)",
                 where.source, bad, where.first_interval + first, worst);
}

}  // namespace

Problem assemble_problem(TimeDomain td, const SolverSpec& spec, const Communicator& comm) {
  // Each process checks its own share; they agree before the first reduction
  // below, so that a bad share fails every process alike instead of leaving
  // the others waiting in it.
  all_fail_alike(comm, [&] {
    validate_intervals(td.interval_begin, td.ninv_rows, td.lambda_t, td.origin);
    validate_pixels(td.pixels, td.nside, td.interval_begin, td.origin);
    validate_samples(td.tod, td.qu_weights, td.interval_begin, td.origin);
    validate_angles(td.psi_rad, td.interval_begin, td.origin);
  });
  warn_if_not_positive_at_zero(td.ninv_rows, td.origin);
  Problem pb;
  pb.first_interval = td.origin.first_interval;
  pb.total_intervals = td.origin.first_interval + td.ninv_rows.size();  // the caller sets the whole scan's count
  const int64_t n_sky = 12ll * td.nside * td.nside;
  pb.plans = std::make_unique<FftPlanCache>(
      fft_planning_from_string(spec.fft_planning), spec.fft_wisdom);
  pb.noise = std::make_unique<InverseNoise>(td.interval_begin, std::move(td.ninv_rows), *pb.plans,
                                            static_cast<std::size_t>(spec.fft_block));

  if (td.pointing)
    pb.pointing = std::move(td.pointing);
  else
    pb.pointing = std::make_unique<Pointing>(
        td.n_stokes == 3 && td.qu_weights.empty()
            ? Pointing::build(td.pixels, td.psi_rad, 3, n_sky)
            : Pointing::from_weights(td.pixels, std::move(td.qu_weights), td.n_stokes, n_sky));
  // The blocks Pᵀ diag(N⁻¹) P summed over every process that sees a pixel, so
  // that all holders of a pixel take the same exclusion decision.
  auto global_blocks = [&](const PixelDomain& d) {
    PixelBlocks b = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
    d.reduce_blocks(b.values, td.n_stokes == 3 ? 6 : 1);  // the same width on every process
    d.reduce_blocks(b.hits, 1);
    return b;
  };
  // Before the exclusion gives more samples pixel −1.
  const std::span<const int32_t> pixel = pb.pointing->pixel_index();
  std::array<double, 1> flagged{static_cast<double>(std::count(pixel.begin(), pixel.end(), kFlaggedPixel))};
  comm.allreduce_sum(flagged);
  pb.flagged_samples = static_cast<std::size_t>(flagged[0]);
  auto domain = std::make_unique<PixelDomain>(PixelDomain::distributed(pb.pointing->sky_pixels(), td.n_stokes, comm));
  pb.observed_pixels = domain->n_global_pixels();
  PixelBlocks blocks = global_blocks(*domain);
  const auto drop = ill_conditioned_pixels(blocks, spec.rcond_threshold);
  // Whether any process drops a pixel: all of them must take the branch below
  // together (it holds reductions).
  std::array<double, 1> any_drop{std::find(drop.begin(), drop.end(), 1) != drop.end() ? 1.0 : 0.0};
  comm.allreduce_sum(any_drop);
  if (any_drop[0] > 0) {
    pb.pointing->remove_pixels(drop);
    domain = std::make_unique<PixelDomain>(PixelDomain::distributed(pb.pointing->sky_pixels(), td.n_stokes, comm));
    blocks = global_blocks(*domain);
  }
  pb.excluded_pixels = pb.observed_pixels - domain->n_global_pixels();
  validate_pixels_left(pb.observed_pixels, domain->n_global_pixels(), spec.rcond_threshold, td.origin);
  // With rcond_threshold 0 a singular block can stay: name it by its HEALPix
  // index, and the key that would have excluded it. Above the cut the
  // exclusion has already dropped such pixels, so only then is it looked for.
  constexpr double kSingularRcond = 1e-14;
  for (std::size_t p = 0; spec.rcond_threshold <= kSingularRcond && p < blocks.n_pixels(); ++p)
    if (!(blocks.rcond(p) > kSingularRcond))
      throw DataError(fmt::format("{}: HEALPix pixel {} (RING, nside {}, {} samples) has a singular I, Q, U block "
                                  "(rcond {:.2g}): it is seen at too few polariser angles; solver.rcond_threshold = "
                                  "{} keeps it (the default 1e-3 excludes such pixels)",
                                  td.origin.source, domain->sky_pixels()[p], td.nside, blocks.hits[p],
                                  blocks.rcond(p), spec.rcond_threshold));
  pb.hits = blocks.hits;
  pb.rcond.resize(blocks.n_pixels());
  for (std::size_t p = 0; p < blocks.n_pixels(); ++p) pb.rcond[p] = blocks.rcond(p);
  pb.bd = std::make_unique<BlockDiagonal>(BlockDiagonal::from(blocks));
  pb.domain = std::move(domain);
  pb.a = std::make_unique<SystemMatrix>(*pb.pointing, *pb.noise, *pb.domain, spec.threads);
  pb.b.assign(pb.domain->size(), 0.0);
  pb.a->rhs(td.tod, pb.b);
  pb.binned_b = binned_rhs(pb, td.tod);
  return pb;
}

}  // namespace mm::exp
