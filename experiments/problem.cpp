#include "experiments/problem.hpp"

#include <healpix_cxx/healpix_base.h>

#include <algorithm>
#include <array>

namespace mm::exp {

Problem assemble_problem(const sim::Observation& obs, const SolverSpec& spec, const Communicator& comm) {
  Problem pb;
  const auto& scan = obs.scan;
  pb.first_interval = scan.first_interval;
  pb.total_intervals = scan.first_interval + scan.n_intervals();  // the caller sets the whole scan's count
  const int64_t n_sky = 12ll * scan.nside * scan.nside;
  pb.plans = std::make_unique<FftPlanCache>(
      spec.fft_planning == "measure" ? FftPlanning::measure : FftPlanning::estimate, spec.fft_wisdom);

  std::vector<std::vector<double>> rows;
  const InverseNoiseRowOptions row_opts{static_cast<std::size_t>(spec.lambda_t), spec.apodize};
  for (std::size_t j = 0; j < scan.n_intervals(); ++j) {
    const sim::NoiseParams np = obs.noise[j];
    rows.push_back(inverse_noise_row([&np](double f) { return np.psd(f); }, np.sample_rate_hz,
                                     scan.interval_begin[j + 1] - scan.interval_begin[j], row_opts));
  }
  pb.noise = std::make_unique<InverseNoise>(scan.interval_begin, std::move(rows), *pb.plans,
                                            static_cast<std::size_t>(spec.fft_block));

  pb.pointing = std::make_unique<Pointing>(Pointing::build(scan.pixels, scan.psi_rad, obs.n_stokes, n_sky));
  // The blocks Pᵀ diag(N⁻¹) P summed over every process that sees a pixel, so
  // that all holders of a pixel take the same exclusion decision.
  auto global_blocks = [&](const PixelDomain& d) {
    PixelBlocks b = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
    d.reduce_blocks(b.values, obs.n_stokes == 3 ? 6 : 1);  // the same width on every process
    d.reduce_blocks(b.hits, 1);
    return b;
  };
  auto domain = std::make_unique<PixelDomain>(PixelDomain::distributed(pb.pointing->sky_pixels(), obs.n_stokes, comm));
  pb.observed_pixels = domain->n_global_pixels();
  PixelBlocks blocks = global_blocks(*domain);
  const auto drop = ill_conditioned_pixels(blocks, spec.rcond_threshold);
  // Whether any process drops a pixel: all of them must take the branch below
  // together (it holds reductions).
  std::array<double, 1> any_drop{std::find(drop.begin(), drop.end(), 1) != drop.end() ? 1.0 : 0.0};
  comm.allreduce_sum(any_drop);
  if (any_drop[0] > 0) {
    pb.pointing->remove_pixels(drop);
    domain = std::make_unique<PixelDomain>(PixelDomain::distributed(pb.pointing->sky_pixels(), obs.n_stokes, comm));
    blocks = global_blocks(*domain);
  }
  pb.excluded_pixels = pb.observed_pixels - domain->n_global_pixels();
  if (domain->n_global_pixels() == 0) throw std::runtime_error("no pixel is well enough observed to solve for");
  pb.bd = std::make_unique<BlockDiagonal>(BlockDiagonal::from(blocks));
  pb.domain = std::move(domain);
  pb.a = std::make_unique<SystemMatrix>(*pb.pointing, *pb.noise, *pb.domain, spec.threads);
  pb.b.assign(pb.domain->size(), 0.0);
  pb.a->rhs(obs.tod, pb.b);
  return pb;
}

}  // namespace mm::exp
