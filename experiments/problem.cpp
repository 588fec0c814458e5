#include "experiments/problem.hpp"

#include <healpix_cxx/healpix_base.h>

namespace mm::exp {

Problem assemble_problem(const sim::Observation& obs, const SolverSpec& spec, const Communicator& comm) {
  Problem pb;
  const auto& scan = obs.scan;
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
  pb.observed_pixels = pb.pointing->n_pixels();
  PixelBlocks blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  const auto drop = ill_conditioned_pixels(blocks, spec.rcond_threshold);
  for (char d : drop) pb.excluded_pixels += d ? 1 : 0;
  if (pb.excluded_pixels > 0) {
    pb.pointing->remove_pixels(drop);
    blocks = PixelBlocks::accumulate(*pb.pointing, *pb.noise);
  }
  if (pb.pointing->n_pixels() == 0) throw std::runtime_error("no pixel is well enough observed to solve for");
  pb.bd = std::make_unique<BlockDiagonal>(BlockDiagonal::from(blocks));
  pb.domain = std::make_unique<PixelDomain>(pb.pointing->sky_pixels(), obs.n_stokes, comm);
  pb.a = std::make_unique<SystemMatrix>(*pb.pointing, *pb.noise, *pb.domain, spec.threads);
  pb.b.assign(pb.domain->size(), 0.0);
  pb.a->rhs(obs.tod, pb.b);
  return pb;
}

}  // namespace mm::exp
