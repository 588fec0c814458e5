#include "bench/kernels.hpp"

#include <omp.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "bench/timer.hpp"
#include "solver/pcg.hpp"
#include "solver/ritz.hpp"
#include "solver/two_level.hpp"

namespace mm::bench {

double triad_gbs(std::size_t n, int threads, int repeats) {
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 0.5;
  const auto ni = static_cast<long>(n);
  const Timing t = time_median(
      [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (long i = 0; i < ni; ++i) a[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] + s * c[static_cast<std::size_t>(i)];
      },
      repeats);
  return 24.0 * static_cast<double>(n) / t.median_s / 1e9;
}

double fft_pair_seconds(std::size_t L, FftPlanCache& plans, int repeats) {
  const auto& p = plans.get(L);
  FftBuffer buf(L);
  for (std::size_t i = 0; i < L; ++i) buf.real()[i] = std::sin(0.1 * static_cast<double>(i));
  // Time enough pairs per repetition that a short transform is not lost in clock noise.
  const int inner = static_cast<int>(std::max<std::size_t>(1, (std::size_t{1} << 22) / L));
  const Timing t = time_median(
      [&] {
        for (int k = 0; k < inner; ++k) {
          fftw_execute_dft_r2c(p.forward, buf.real(), buf.spectrum());
          fftw_execute_dft_c2r(p.backward, buf.spectrum(), buf.real());
          buf.real()[0] *= 1e-6;  // keep values bounded
        }
      },
      repeats);
  return t.median_s / inner;
}

std::vector<Row> pointing_rows(const Pointing& p, double triad_gbs_1, const Settings& s) {
  const std::size_t n = p.n_samples();
  std::vector<double> tod(n, 1.0), map(p.cols(), 1.0);
  const double ns = 1e9 / static_cast<double>(n);
  // Bytes streamed per sample: int32 index + weights (16 B dense, 1 B tabled,
  // none for I) + the TOD value (read or written); the map itself stays in cache.
  const double bytes = p.bytes_per_sample() + 8.0;
  const double floor = bytes / triad_gbs_1;  // GB/s = bytes per ns
  const std::string v = p.n_stokes() == 1          ? "I"
                        : !p.weights_in_table()     ? "IQU dense weights"
                        : p.walks_runs()            ? "IQU tabled weights, runs"
                                                    : "IQU tabled weights, samples";
  const Timing dep = time_median([&] { p.depoint(map, 0, n, tod.data()); }, s.repeats);
  const Timing pt = time_median([&] { p.point_add(tod.data(), 0, n, map); }, s.repeats);
  return {{"P x (de-pointing)", v, 1, n, dep.median_s * ns, "stream bytes / triad", floor},
          {"P^T y (pointing)", v, 1, n, pt.median_s * ns, "stream bytes / triad", floor}};
}

std::vector<Row> inverse_noise_rows(std::size_t n, const std::vector<std::size_t>& lambdas, double sample_rate_hz,
                                    const Settings& s) {
  std::vector<Row> rows;
  FftPlanCache plans(s.planning, s.wisdom);
  const double fknee = 1.0, sigma2 = 8.8e-10, t_samp = 1.0 / sample_rate_hz;
  const auto psd = [&](double f) { return f == 0 ? std::numeric_limits<double>::infinity() : sigma2 * t_samp * (1 + (fknee / f) * (fknee / f)); };
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::cos(0.01 * static_cast<double>(i));
  for (std::size_t lam : lambdas) {
    auto row = inverse_noise_row(psd, sample_rate_hz, n, {lam, false});
    const InverseNoise noise({0, n}, {std::move(row)}, plans);
    const std::size_t L = noise.block(0).block_length();
    const double pair = fft_pair_seconds(L, plans, s.repeats);
    const double floor = pair * static_cast<double>(noise.block(0).n_blocks()) / static_cast<double>(n) * 1e9;
    const Timing t = time_median([&] { noise.apply(x, y); }, s.repeats);
    rows.push_back({"N^-1 y", "lambda_t=" + std::to_string(lam) + " L=" + std::to_string(L), 1, n,
                    t.median_s / static_cast<double>(n) * 1e9, "its FFT pairs alone", floor});
  }
  return rows;
}

std::vector<Row> block_length_rows(const exp::Problem& pb, const std::vector<std::size_t>& lengths,
                                   const std::vector<std::vector<double>>& noise_rows, const Settings& s) {
  std::vector<Row> out;
  FftPlanCache plans(s.planning, s.wisdom);
  const std::size_t n = pb.pointing->n_samples();
  std::vector<std::size_t> begin(pb.noise->n_intervals() + 1);
  for (std::size_t j = 0; j < pb.noise->n_intervals(); ++j) begin[j + 1] = pb.noise->interval_end(j);
  for (std::size_t L : lengths) {
    const InverseNoise noise(begin, noise_rows, plans, L);
    const SystemMatrix a(*pb.pointing, noise, *pb.domain, 1);
    std::vector<double> x(a.cols(), 1e-5), y(a.cols());
    const Timing t = time_median([&] { a.apply(x, y); }, s.repeats);
    out.push_back({"A*x by FFT length", "L=" + std::to_string(noise.block(0).block_length()) + (L ? "" : " (auto)"), 1,
                   n, t.median_s / static_cast<double>(n) * 1e9, "", 0});
  }
  return out;
}

std::vector<Row> two_level_rows(const exp::Problem& pb, const std::vector<std::size_t>& dims, const Settings& s) {
  std::vector<Row> out;
  const std::size_t n = pb.pointing->n_samples(), np = pb.domain->size();
  const double per = 1e9 / static_cast<double>(n);
  std::vector<double> r(np), z(np), ax(np);
  for (std::size_t i = 0; i < np; ++i) r[i] = std::sin(0.37 * static_cast<double>(i));
  const Timing ta = time_median([&] { pb.a->apply(r, ax); }, s.repeats);
  const Timing tb = time_median([&] { pb.bd->apply(r, z); }, s.repeats);
  out.push_back({"M_BD r", "for the two-level rows", 1, n, tb.median_s * per, "A*x", ta.median_s * per});
  std::vector<std::vector<double>> cols;
  for (std::size_t d : dims) {
    while (cols.size() < d) {  // independent, smooth columns
      const double k = 0.001 * static_cast<double>(cols.size() + 1);
      std::vector<double> c(np);
      for (std::size_t i = 0; i < np; ++i) c[i] = std::cos(k * static_cast<double>(i)) + 1e-3 * std::sin(static_cast<double>(i * (cols.size() + 3)));
      cols.push_back(std::move(c));
    }
    for (const CoarseStorage storage : {CoarseStorage::float32, CoarseStorage::float64}) {
      const auto tl = TwoLevel::build(*pb.bd, CoarseSpace::dense(cols, np, pb.domain->n_stokes()), *pb.a,
                                      DeflationVariant::adef1, storage);
      const Timing t = time_median([&] { tl->apply(r, z); }, s.repeats);
      out.push_back({"two-level A-DEF1 application", "dim_z=" + std::to_string(d) + " " + to_string(storage), 1, n,
                     t.median_s * per, "A*x", ta.median_s * per});
    }
  }
  // The application's dense part for a block of s right-hand sides (issue 32,
  // item 1): y = Cᵀ R and C Y with C (np × d) in double, one matrix–matrix
  // product each for the block against s = 1's two matrix–vector products;
  // per right-hand side and sample, beside A·x.
  if (!dims.empty()) {
    const auto d = static_cast<Eigen::Index>(dims.back()), rows = static_cast<Eigen::Index>(np);
    Eigen::MatrixXd c(rows, d);
    for (Eigen::Index j = 0; j < d; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) c(i, j) = std::cos(0.001 * static_cast<double>((j + 1) * i));
    const int eigen_threads = Eigen::nbThreads();
    Eigen::setNbThreads(1);  // one thread, as the rows above
    for (const Eigen::Index block : {1, 2, 4, 8, 16}) {
      Eigen::MatrixXd rs = Eigen::MatrixXd::Ones(rows, block), y(d, block), back(rows, block);
      const Timing t = time_median(
          [&] {
            y.noalias() = c.transpose() * rs;
            back.noalias() = c * y;
          },
          s.repeats);
      out.push_back({"coarse products C^T R, C Y per RHS", "dim_z=" + std::to_string(d) + " block=" + std::to_string(block), 1,
                     n, t.median_s / static_cast<double>(block) * per, "A*x", ta.median_s * per});
    }
    Eigen::setNbThreads(eigen_threads);
  }
  return out;
}

std::vector<Row> setup_rows(const exp::Problem& pb, const std::vector<std::size_t>& dims, std::size_t krylov,
                            const Settings& s) {
  std::vector<Row> out;
  const std::size_t n = pb.pointing->n_samples(), np = pb.domain->size();
  const double per = 1e9 / static_cast<double>(n);
  std::vector<double> b(np), ax(np);
  for (std::size_t i = 0; i < np; ++i) b[i] = std::sin(0.37 * static_cast<double>(i)) + 0.1;
  const Timing ta = time_median([&] { pb.a->apply(b, ax); }, s.repeats);
  // The Krylov basis: an M_BD PCG of exactly `krylov` iterations (a tolerance
  // it cannot reach), its Lanczos vectors and their products kept; the same
  // without the products for the route that multiplies A Z anew.
  PcgOptions opt;
  opt.keep_lanczos_vectors = true;
  opt.keep_lanczos_products = true;
  const SolveResult with_products =
      pcg(*pb.a, *pb.bd, b, *pb.domain, {1e-300, static_cast<int>(krylov)}, nullptr, opt);
  SolveResult without;  // what lanczos_ritz reads, without the products (not copied only to be dropped)
  without.alpha = with_products.alpha;
  without.beta = with_products.beta;
  without.lanczos_vectors = with_products.lanczos_vectors;
  const std::string m = " m=" + std::to_string(with_products.iterations);
  for (std::size_t d : dims) {
    const double floor = static_cast<double>(d) * ta.median_s * per;
    const std::string v = "dim_z=" + std::to_string(d) + m;
    for (const SolveResult* prior : std::vector<const SolveResult*>{&without, &with_products}) {
      const bool from_basis = prior == &with_products;
      std::vector<double> ritz_s, az_s, factor_s, correction_s, total_s;
      for (int rep = 0; rep < std::max(1, s.repeats / 3); ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        RitzSpace rs = lanczos_ritz(*prior, *pb.domain, {std::numeric_limits<double>::infinity(), d});
        const double t_ritz = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto tl = from_basis && rs.has_az ? TwoLevel::build_with_products(*pb.bd, std::move(rs.z), std::move(rs.az), *pb.a,
                                                                   DeflationVariant::adef2)
                                   : TwoLevel::build(*pb.bd, std::move(rs.z), *pb.a, DeflationVariant::adef2);
        total_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        ritz_s.push_back(t_ritz);
        az_s.push_back(tl->setup().az_s);
        factor_s.push_back(tl->setup().factor_s);
        correction_s.push_back(tl->setup().correction_s);
      }
      const std::string k = from_basis ? "a posteriori set-up, A Z from the basis" : "a posteriori set-up, A Z anew";
      const std::string f = "dim Z A-products";
      out.push_back({k, v, 1, n, median(total_s) * per, f, floor});
      out.push_back({"  Ritz vectors" + std::string(from_basis ? " and A Z = (A V) Y" : " Z = V Y"), v, 1, n,
                     median(ritz_s) * per, f, floor});
      if (!from_basis) out.push_back({"  A Z by A-products", v, 1, n, median(az_s) * per, f, floor});
      out.push_back({"  E = Z^T A Z, factorised", v, 1, n, median(factor_s) * per, f, floor});
      out.push_back({"  C = Z - M_BD A Z", v, 1, n, median(correction_s) * per, f, floor});
    }
  }
  return out;
}

std::vector<Row> system_rows(const exp::Problem& pb, int threads, double fft_floor_ns, const Settings& s) {
  std::vector<Row> rows;
  const std::size_t n = pb.pointing->n_samples();
  const double per = 1e9 / static_cast<double>(n);
  const std::string v = "IQU threads=" + std::to_string(threads);
  const SystemMatrix a(*pb.pointing, *pb.noise, *pb.domain, threads);
  std::vector<double> x(a.cols(), 1e-5), y(a.cols());
  const Timing ta = time_median([&] { a.apply(x, y); }, s.repeats);
  rows.push_back({"A*x", v, threads, n, ta.median_s * per, "FFT pairs alone (1 thread)", fft_floor_ns});
  if (pb.pointing->walks_runs()) {  // the same product walking the samples, not the runs, for the gain
    const Pointing samples = pb.pointing->without_runs();
    const SystemMatrix as(samples, *pb.noise, *pb.domain, threads);
    const Timing ts = time_median([&] { as.apply(x, y); }, s.repeats);
    rows.push_back({"A*x, kernels walking samples", v, threads, n, ts.median_s * per, "FFT pairs alone (1 thread)",
                    fft_floor_ns});
  }
  if (pb.pointing->weights_in_table()) {  // the same product with the weights held dense, for the gain
    const Pointing dense = pb.pointing->with_dense_weights();
    const SystemMatrix ad(dense, *pb.noise, *pb.domain, threads);
    const Timing td = time_median([&] { ad.apply(x, y); }, s.repeats);
    rows.push_back({"A*x, dense weights", v, threads, n, td.median_s * per, "FFT pairs alone (1 thread)", fft_floor_ns});
  }

  // The split, from a separate timed pass (the clocks cost a little).
  a.set_timing(true);
  for (int r = 0; r < s.repeats; ++r) a.apply(x, y);
  const auto& tm = a.timings();
  const double k = per / static_cast<double>(tm.products);
  rows.push_back({"A*x part: de-pointing", v, threads, n, tm.depoint_s * k, "", 0});
  rows.push_back({"A*x part: N^-1 (FFT + spectrum)", v, threads, n, tm.fft_s * k, "FFT pairs alone (1 thread)", fft_floor_ns});
  rows.push_back({"A*x part: pointing", v, threads, n, tm.point_s * k, "", 0});

  // Set-up of M_BD (accumulate the 3×3 blocks, invert them), in A-products.
  const Timing tsetup = time_median(
      [&] { (void)BlockDiagonal::from(PixelBlocks::accumulate(*pb.pointing, *pb.noise)); }, s.repeats);
  rows.push_back({"M_BD set-up", v, threads, n, tsetup.median_s * per, "A*x", ta.median_s * per});

  const Timing tm_bd = time_median([&] { pb.bd->apply(x, y); }, s.repeats);
  rows.push_back({"M_BD r", v, threads, n, tm_bd.median_s * per, "A*x", ta.median_s * per});

  // Full PCG iterations: a tolerance it cannot reach, a fixed iteration count.
  const int iters = 20;
  const Timing tp = time_median([&] { (void)pcg(a, *pb.bd, pb.b, *pb.domain, {1e-30, iters}); }, std::max(3, s.repeats / 2));
  // Each call makes iters + 1 A-products (the final true residual): count iterations as such.
  rows.push_back({"PCG iteration", v, threads, n, tp.median_s / (iters + 1) * per, "A*x", ta.median_s * per});
  return rows;
}

}  // namespace mm::bench
