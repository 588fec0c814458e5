#include "experiments/run/memory_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/band_toeplitz.hpp"
#include "solver/pixel_runs.hpp"
#include "solver/ritz_accumulator.hpp"

namespace mm::exp {

MemoryEstimate estimate_memory(const RunSpec& run, const OutputSpec& output, int processes,
                               const ImportCounts* counts) {
  MemoryEstimate m;
  const bool imported = run.input.enabled();
  // An import's pixel count is unknown until its indices are read (counts):
  // else the samples and the sky bound it.
  const std::size_t import_pixels =
      counts ? counts->observed_pixels
             : std::min(run.input.samples,
                        12 * static_cast<std::size_t>(run.input.nside) * static_cast<std::size_t>(run.input.nside));
  m.size = imported ? sim::ScanSize{run.input.samples, run.input.intervals, import_pixels} : scan_size(run.scan);
  const bool import_tabled = counts && counts->weights_tabled;
  // Under MPI each process holds its share of the intervals, balanced by
  // samples, and about as large a share of the pixels (those its intervals
  // see): the per-sample and per-pixel parts divide by the process count;
  // the sky maps, the FFT buffers, the longest interval's noise and the
  // process itself do not.
  const double share = 1.0 / std::max(1, processes);
  const double n = static_cast<double>(m.size.samples) * share;
  const double longest = static_cast<double>(m.size.samples) / static_cast<double>(std::max<std::size_t>(1, m.size.intervals));
  const int n_stokes = imported ? run.input.n_stokes : run.scan.polariser == sim::Polariser::none ? 1 : 3;
  // Simulated: the scan is streamed in blocks of 65,536 samples into P and
  // the TOD (simulated_share.hpp), whose 8 B a sample stay; then the noise of
  // each interval is drawn on a periodic grid of M = 2^⌈log2 2n⌉ samples: M
  // reals, M/2 complex bins and FFTW's plan for one of them at a time (about 16 B a point
  // measured), 32 B a point at the longest interval.
  // Imported: P is built from blocks of 65,536 rows as they are read (the
  // pixels, the weights as stored and their Q, U pairs: 48 B a row at I Q U),
  // then the TOD is read whole.
  double grid = 2;
  while (grid < 2 * longest) grid *= 2;
  const double import_block = 65536.0 * (8 + 8 * n_stokes + 16);
  const double scan_block = 65536.0 * 16;
  // What the operators' assembly holds besides them: the TOD.
  const double held_time_domain = 8 * n;
  // P holds a 4 B pixel index a sample, and its Q, U weights at 1 B a sample
  // where the data take few distinct pairs. Every simulated schedule does (45°
  // steps), and P tables them from the angles as it is built. An import's
  // weights are counted dense (16 B a sample) unless counted tabled: an
  // upper bound, since they are only known once read.
  // Tabled, it also indexes its runs of one pixel: 8 B a run, held only where
  // they average 4 samples or more, so at most 2 B a sample (pixel_runs.hpp;
  // about 1 at case 1). An import's runs are counted from its pixels (each
  // process's share starts a run of its own); a simulated scan's are not
  // known before it is made, and are counted at the bound.
  const bool tabled = n_stokes == 3 && !(imported && !import_tabled);
  double runs = 0;
  if (tabled && imported && counts && counts->pixel_runs > 0) {
    const auto here = static_cast<std::size_t>(std::ceil(static_cast<double>(counts->pixel_runs) * share)) + 1;
    const auto samples_here = static_cast<std::size_t>(n);
    runs = PixelRuns::held(here, samples_here) ? static_cast<double>(PixelRuns::bytes_of(here)) : 0;
  } else if (tabled) {
    runs = 8.0 / static_cast<double>(PixelRuns::kMinMeanLength) * n;
  }
  const double pointing = (4 + (n_stokes == 3 ? (tabled ? 1 : 16) : 0)) * n + runs;
  m.simulation_bytes = imported ? 8 * n + import_block : 8 * n + pointing + scan_block + 32 * grid;
  const double pixels = static_cast<double>(m.size.pixels_estimate) * 1.1 * share;  // edge pixels
  // PCG's x, r, z, p, q, b and M_BD's blocks and inverse, per pixel.
  const double pixel_domain = pixels * (6 * n_stokes + 2 * (n_stokes == 3 ? 6 : 1) + 1) * 8;
  // N⁻¹'s FFTs at the overlap-save length L the solver will choose: one
  // buffer of L reals and L/2 + 1 complex bins a thread, FFTW's plans for L
  // (about 16 B a point), and each interval's real spectrum (L/2 + 1) and row.
  // The band is clipped to the interval, as the solver clips it (band_toeplitz.cpp).
  const auto lambda = std::min(static_cast<std::size_t>(std::max(0, run.solver.lambda_t)),
                               static_cast<std::size_t>(std::max(1.0, longest)) - 1);
  const double fft_length = static_cast<double>(
      run.solver.fft_block > 0 ? static_cast<std::size_t>(run.solver.fft_block)
                               : BandToeplitz::choose_block_length(static_cast<std::size_t>(longest), lambda));
  const double intervals_here = std::ceil(static_cast<double>(m.size.intervals) * share);
  const double fft = 16 * fft_length * (std::max(1, run.solver.threads) + 1) +  // auto threads (0): counted as 1
                     intervals_here * 8 * (fft_length / 2 + 1 + static_cast<double>(lambda) + 1);
  const double dense_index = 4.0 * 12 * run.scan.nside * run.scan.nside;
  m.solver_bytes = pointing + pixel_domain + fft + dense_index;

  // One pixel vector (x, r, b, a basis vector, a column of Z).
  const double vec = pixels * n_stokes * 8;
  const SolverSpec& sv = run.solver;
  const bool posterior = sv.a_posteriori();  // a prior b
  const bool cg_from_first = sv.z_from_first_solve(run.noise.realisations);
  // Beside each b its Pᵀ diag(N⁻¹) d for the binned map (map_products.hpp).
  m.rhs_bytes = vec * (run.noise.realisations - 1 + (posterior && !cg_from_first ? 1 : 0) + run.noise.realisations);
  // a_posteriori: Arnoldi basis of krylov_steps + 1 vectors and the Hessenberg
  // matrix; a_posteriori_cg: PCG keeps one Lanczos vector per iteration of its
  // prior (or first) solve, at most max_iterations + 1.
  double basis = 0;
  if (sv.coarse_space == "a_posteriori") basis = sv.krylov_steps + 1.0;
  if (sv.coarse_space == "a_posteriori_cg") basis = sv.max_iterations + 1.0;
  // With az_from_krylov each basis vector's product A v is held beside it.
  const double per_basis_vector = sv.az_from_krylov && basis > 0 ? 2 : 1;
  double krylov = per_basis_vector * basis * vec + basis * basis * 8;
  // prior_vectors regenerated: only a block of incoming vectors (Z_D and
  // A Z_D, accumulated as they come, are the coarse space's, below).
  if (sv.coarse_space == "a_posteriori_cg" && sv.prior_vectors == "regenerated")
    krylov = per_basis_vector * static_cast<double>(RitzAccumulator::kBlock) * vec;
  // a_posteriori_restart: the harvest keeps a Lanczos vector and its product
  // per iteration, until Z_D and A Z_D are formed from them.
  if (sv.coarse_space == "a_posteriori_restart") {
    basis = std::min(sv.harvest_iterations, sv.max_iterations);
    krylov = 2 * basis * vec + basis * basis * 8;
  }
  // solver.refine_solves: a refining solve keeps p and A p per iteration (at
  // most max_iterations), then the Rayleigh–Ritz basis adds Z_D and A Z_D
  // (at most that many again, bounded like the prior's basis).
  if (sv.coarse_space == "a_posteriori_cg" && sv.refine_solves > 0 && run.noise.realisations > 1) {
    const double kept = sv.max_iterations + 1.0;
    krylov = std::max(krylov, 4 * kept * vec + 4 * kept * kept * 8);
  }
  // The spectrum study runs after the solve (the coarse space's basis is gone).
  const double steps = output.spectrum_steps;
  if (steps > 0) krylov = std::max(krylov, (steps + 1) * vec + steps * steps * 8);
  m.krylov_bytes = krylov;
  if (sv.preconditioner == "two_level") {
    // The set-up's peak: A Z (then C) in double, plus C's float32 copy made
    // before the double one is freed; float64 keeps C alone (auto may take
    // either: counted as float32, the larger peak).
    const double c_peak = sv.coarse_storage != "float64" ? 1.5 : 1.0;
    double dim = 0;
    if (sv.coarse_space == "a_priori") {
      dim = static_cast<double>(m.size.intervals);
      if (sv.rank > 0) dim = std::min(dim, static_cast<double>(sv.rank));
      m.coarse_bytes = c_peak * dim * vec;  // A Z / C only: Z_S is one group index per interval
      // The binned columns are dense: one more n × dim Z. `auto` takes them
      // where hit fractions coincide, which the slow polariser's repeated
      // scans give (imports: counted, as their schedule is unknown).
      const bool binned = sv.a_priori_columns == "binned" ||
                          (sv.a_priori_columns == "auto" && (imported || run.scan.polariser == sim::Polariser::slow));
      if (binned && dim > 1) m.coarse_bytes += dim * vec;
    } else {
      dim = basis;
      if (sv.rank > 0) dim = std::min(dim, static_cast<double>(sv.rank));
      m.coarse_bytes = (1 + c_peak) * dim * vec + dim * dim * 8;  // Z, A Z / C, and E = Zᵀ A Z
    }
  }
  // A reference solve holds a second set of PCG vectors.
  const double reference = sv.reference_tolerance > 0 ? 5 * vec : 0;
  m.solver_bytes += reference;
  if (run.sky.enabled && !imported) {
    const double nside = run.sky.nside;
    const double lmax = run.sky.lmax > 0 ? run.sky.lmax : 2 * nside;
    // Three a_lm sets and two maps at the sky's nside at once (cmb_sky.hpp).
    m.sky_bytes = 3 * (lmax + 1) * (lmax + 2) / 2 * 16 + 2 * 12 * nside * nside * 8;
  }
  // The sky degraded to the scan's nside stays until the problem is assembled
  // (the map errors are taken from it at the solved pixels, then it is freed).
  if (run.sky.enabled && !imported) m.map_sky_bytes = 3.0 * 12 * run.scan.nside * run.scan.nside * 8;
  // Open MPI's initialisation, the binary and its libraries: 22–31 MiB
  // measured on this project's 2-core machines (`mapmaker --version` alone
  // peaks at 22 MiB).
  m.process_bytes = 28.0 * 1024 * 1024;
  // Phases: sky, then simulation (the sky maps at the map's nside stay), then
  // the operators and every b while the TOD and those maps are still held,
  // then (both freed) the coarse space and the solves.
  m.peak_bytes = m.process_bytes +
                 std::max({m.sky_bytes + m.map_sky_bytes, m.simulation_bytes + m.map_sky_bytes,
                           held_time_domain + m.solver_bytes + m.rhs_bytes + m.map_sky_bytes,
                           m.solver_bytes + m.rhs_bytes + m.krylov_bytes + m.coarse_bytes});
  return m;
}

std::string human_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024 && u < 4) {
    bytes /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace mm::exp
