// mapmaker-bench: ns per sample of every kernel of the standard solver on the
// paper's case 1, each beside a floor measured in the same process. Writes
// results/bench/bench.tsv and bench_noise.png; see docs/performance.md.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <malloc.h>
#include <iostream>
#include <sstream>
#include <string>

#include <spdlog/spdlog.h>

#include "bench/fft_layouts.hpp"
#include "bench/kernels.hpp"
#include "bench/memory_rows.hpp"
#include "bench/timer.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/simulated_share.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "mapmaker_commit.hpp"
#include "plots/gnuplot.hpp"
#include "sim/cmb_sky.hpp"
#include "sim/grid_scan.hpp"
#include "sim/observation.hpp"

namespace {

const char* kHelp = R"(usage: mapmaker-bench [--out DIR] [--repeats N] [--planning estimate|measure|patient]
                      [--wisdom FILE] [--lambda-max N] [--quick] [--only SECTIONS]

Times, in ns per sample and as the median of N repetitions (default 7), the
kernels of the standard map-making solver on the paper's case 1 (grid scan,
1.0e6 samples, I Q U, lambda_t = 8192 unless --quick), each beside a floor
measured in the same run: stream triad bandwidth, FFT pairs alone. Writes
DIR/bench.tsv (default results/bench) and DIR/bench_noise.png.

  --planning MODE   FFTW planning (default measure; plans kept in --wisdom)
  --wisdom FILE     FFTW wisdom file (default DIR/fftw.wisdom)
  --lambda-max N    largest lambda_t of the N^-1 sweep (default 524288 = 2^19)
  --quick           a small problem and short sweep (a smoke test, seconds)
  --only SECTIONS   comma-separated sections to run (default all): triad, fft,
                    pointing, system, two_level, setup, fft_length, noise, scans,
                    memory (the rows of this process's own memory come with every run)

The memory section runs the mapmaker binary beside this one (and mpirun for
its 2-process rows) on imported and simulated case 1 and on a multi-interval
import at two sizes, and reports each run's peak resident memory beside its
target (docs/performance.md, "Memory").
)";

const std::vector<std::string> kSections{"triad", "fft",   "pointing", "system", "two_level",
                                         "setup", "fft_length", "noise", "scans", "memory"};

// Resident set size now, after returning freed heap pages to the system (so
// the figure counts live data, not what malloc keeps for reuse).
double current_rss_bytes() {
  malloc_trim(0);
  std::ifstream in("/proc/self/statm");
  double pages = 0, rss = 0;
  in >> pages >> rss;
  return rss * 4096.0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mm;
  std::string out = "results/bench", wisdom;
  bench::Settings settings;
  std::size_t lambda_max = std::size_t{1} << 19;
  bool quick = false;
  std::vector<std::string> only;  // empty: every section
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        std::cout << kHelp;
        return 0;
      } else if (a == "--out") out = value();
      else if (a == "--repeats") settings.repeats = std::max(1, std::stoi(value()));
      else if (a == "--wisdom") wisdom = value();
      else if (a == "--lambda-max") lambda_max = std::stoul(value());
      else if (a == "--quick") quick = true;
      else if (a == "--only") {
        std::stringstream list(value());
        for (std::string s; std::getline(list, s, ',');) {
          if (std::find(kSections.begin(), kSections.end(), s) == kSections.end())
            throw std::invalid_argument("--only: unknown section \"" + s + "\" (expected triad, fft, pointing, system, "
                                        "two_level, setup, fft_length, noise, scans, memory)");
          only.push_back(s);
        }
      }
      else if (a == "--planning") {
        const std::string v = value();
        try {
          settings.planning = fft_planning_from_string(v);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(std::string("--planning: ") + e.what());
        }
      } else throw std::invalid_argument("unknown option " + a);
    }
  } catch (const std::exception& e) {
    std::cerr << "mapmaker-bench: " << e.what() << "\n" << kHelp;
    return 2;
  }
  try {
    std::filesystem::create_directories(out);
    settings.wisdom = wisdom.empty() ? out + "/fftw.wisdom" : wisdom;
    if (quick) lambda_max = std::min<std::size_t>(lambda_max, 1 << 12);

    // Case 1 as the quickstart runs it (or a small grid for --quick).
    YAML::Node spec = YAML::Load("name: bench\n");
    if (quick) {
      spec["scan"]["nside"] = 64;
      spec["scan"]["grid"]["lines"] = 32;
      spec["scan"]["grid"]["passes"] = 2;
      spec["sky"]["nside"] = 64;
      spec["solver"]["lambda_t"] = 512;
    }
    spec["solver"]["fft_planning"] = to_string(settings.planning);
    spec["solver"]["fft_wisdom"] = settings.wisdom;
    const exp::RunSpec run = exp::parse_experiment(spec, "bench", MAPMAKER_SOURCE_ROOT).runs.at(0);

    spdlog::info("simulating case 1 ({} samples)", exp::scan_size(run.scan).samples);
    const auto sky = sim::degrade(sim::simulate_cmb({run.sky.cl_file, run.sky.nside, run.sky.lmax, run.sky.fwhm_arcmin,
                                                     run.sky.seed}),
                                  run.scan.nside);
    const sim::NoiseParams np = exp::noise_params(run, run.noise.fknee_hz);
    auto scan = sim::grid_scan(run.scan.grid, run.scan.polariser);
    std::vector<sim::NoiseParams> noises(scan.n_intervals(), np);
    auto obs = std::make_unique<sim::Observation>(
        sim::observe(std::move(scan), sky, std::move(noises), 3, {run.seed, 0, true, true}));
    SerialCommunicator comm;
    spdlog::info("assembling the problem (FFTW {} plans)", run.solver.fft_planning);
    const double rss_before = current_rss_bytes();
    exp::Problem pb = exp::assemble_problem(exp::simulated_time_domain(*obs, run.solver, 0), run.solver, comm);
    const std::size_t n = obs->scan.n_samples();
    obs.reset();
    const double rss_solve = current_rss_bytes();

    std::vector<bench::Row> rows;
    const auto want = [&](const char* section) {
      return only.empty() || std::find(only.begin(), only.end(), section) != only.end();
    };
    spdlog::info("triad");
    const std::size_t triad_n = quick ? (1u << 20) : (1u << 24);
    const double bw1 = bench::triad_gbs(triad_n, 1, settings.repeats);
    const double bw2 = bench::triad_gbs(triad_n, 2, settings.repeats);
    if (want("triad")) {
      rows.push_back({"triad", "GB/s", 1, triad_n, bw1, "", 0});
      rows.push_back({"triad", "GB/s", 2, triad_n, bw2, "", 0});
    }

    spdlog::info("FFT floor at the problem's block length");
    FftPlanCache plans(settings.planning, settings.wisdom);
    const auto& blk = pb.noise->block(0);
    const double pair_s = bench::fft_pair_seconds(blk.block_length(), plans, settings.repeats);
    const double fft_floor = pair_s * static_cast<double>(blk.n_blocks()) / static_cast<double>(n) * 1e9;
    rows.push_back({"FFT pairs alone", "L=" + std::to_string(blk.block_length()) + " blocks=" +
                                           std::to_string(blk.n_blocks()), 1, n, fft_floor, "", 0});

    if (want("fft")) {
      spdlog::info("FFT layouts at the problem's block length");
      for (auto& r : bench::fft_layout_rows(blk.block_length(), {1, 2, 3, static_cast<int>(blk.n_blocks())}, settings))
        rows.push_back(r);

      spdlog::info("FFT pairs by length");
      for (std::size_t L = quick ? (1u << 10) : (1u << 12); L <= (quick ? (1u << 14) : (1u << 21)); L <<= 1) {
        const double t = bench::fft_pair_seconds(L, plans, settings.repeats);
        rows.push_back({"FFT pair (r2c + c2r)", "L=" + std::to_string(L), 1, L, t / static_cast<double>(L) * 1e9, "", 0});
      }
    }

    if (want("pointing")) {
      spdlog::info("pointing kernels");
      for (auto& r : bench::pointing_rows(*pb.pointing, bw1, settings)) rows.push_back(r);
      if (pb.pointing->walks_runs())
        for (auto& r : bench::pointing_rows(pb.pointing->without_runs(), bw1, settings)) rows.push_back(r);
      if (pb.pointing->weights_in_table())
        for (auto& r : bench::pointing_rows(pb.pointing->with_dense_weights(), bw1, settings)) rows.push_back(r);
      // The same scan, total intensity only.
      auto iscan = sim::grid_scan(run.scan.grid, sim::Polariser::none);
      const Pointing ip = Pointing::build(iscan.pixels, iscan.psi_rad, 1, 12ll * run.scan.nside * run.scan.nside);
      for (auto& r : bench::pointing_rows(ip, bw1, settings)) rows.push_back(r);
    }

    if (want("system")) {
      spdlog::info("A*x, M_BD and PCG iterations");
      for (int t : {1, 2})
        for (auto& r : bench::system_rows(pb, t, fft_floor, settings)) rows.push_back(r);
      // The same at λ_T = 1024 (256 with --quick), one thread: the side-by-side
      // with the peer was made at 1024 and 8192 (docs/performance.md).
      exp::SolverSpec short_band = run.solver;
      short_band.lambda_t = quick ? 256 : 1024;
      spdlog::info("A*x and PCG iterations at lambda_t = {}", short_band.lambda_t);
      const auto short_obs = std::make_unique<sim::Observation>(sim::observe(
          sim::grid_scan(run.scan.grid, run.scan.polariser), sky, {np}, 3, {run.seed, 0, true, true}));
      exp::Problem spb =
          exp::assemble_problem(exp::simulated_time_domain(*short_obs, short_band, 0), short_band, comm);
      const auto& sblk = spb.noise->block(0);
      const double short_floor = bench::fft_pair_seconds(sblk.block_length(), plans, settings.repeats) *
                                 static_cast<double>(sblk.n_blocks()) / static_cast<double>(n) * 1e9;
      for (auto r : bench::system_rows(spb, 1, short_floor, settings)) {
        r.variant += " lambda_t=" + std::to_string(short_band.lambda_t);
        rows.push_back(r);
      }
    }

    if (want("two_level")) {
      spdlog::info("two-level application for dim Z = 1 ... 128");
      std::vector<std::size_t> dims;
      for (std::size_t d = 1; d <= (quick ? 8u : 128u); d *= 2) dims.push_back(d);
      for (auto& r : bench::two_level_rows(pb, dims, settings)) rows.push_back(r);
    }

    if (want("setup")) {
      const std::vector<std::size_t> dims = quick ? std::vector<std::size_t>{8, 16} : std::vector<std::size_t>{64, 256, 512};
      spdlog::info("a posteriori set-up for dim Z = {}", fmt::join(dims, ", "));
      for (auto& r : bench::setup_rows(pb, dims, quick ? 24 : 600, settings)) rows.push_back(r);
    }

    if (!quick && want("fft_length")) {
      spdlog::info("A*x by FFT length");
      std::vector<std::vector<double>> noise_rows;
      for (std::size_t j = 0; j < pb.noise->n_intervals(); ++j) {
        const auto r = pb.noise->block(j).row();
        noise_rows.emplace_back(r.begin(), r.end());
      }
      const std::size_t lam = pb.noise->block(0).lambda();
      std::vector<std::size_t> lengths{0};
      for (std::size_t L = 1u << 15; L <= (1u << 19); L <<= 1)
        if (L > 2 * lam) lengths.push_back(L);
      for (auto& r : bench::block_length_rows(pb, lengths, noise_rows, settings)) rows.push_back(r);
    }

    if (want("noise")) {
      spdlog::info("N^-1 y for lambda_t = 2^10 ... {}", lambda_max);
      std::vector<std::size_t> lambdas;
      for (std::size_t l = quick ? 256 : 1024; l <= lambda_max; l <<= 1) lambdas.push_back(l);
      for (auto& r : bench::inverse_noise_rows(n, lambdas, run.scan.sample_rate_hz, settings)) rows.push_back(r);
    }

    // What the solve holds, counted from the data structures: the compressed
    // pointing, one FFT buffer per thread, and the pixel-domain vectors.
    const double pointing_bytes = pb.pointing->bytes_per_sample() * static_cast<double>(n);
    const double fft_bytes = 8.0 * 1.5 * static_cast<double>(pb.noise->max_block_length());
    const double pixel_bytes = 8.0 * static_cast<double>(pb.domain->size()) * (6 + 2 + 1);  // PCG vectors, M_BD
    rows.push_back({"solve data: pointing", "bytes per sample", 1, n, pointing_bytes / static_cast<double>(n), "", 0});
    rows.push_back({"solve data: FFT buffer + pixel domain", "bytes per sample", 1, n,
                    (fft_bytes + pixel_bytes) / static_cast<double>(n), "", 0});
    rows.push_back({"resident during solve", "bytes per sample", 1, n, rss_solve / static_cast<double>(n), "", 0});

    // Simulation cost of each scan at its default size: the pointing (pixels
    // and angles), the 1/f noise of its intervals, and the bytes it holds.
    if (want("scans")) spdlog::info("scan and noise generation");
    for (const char* type : {"grid", "small_circles", "big_circles"}) {
      if (!want("scans")) break;
      YAML::Node t = YAML::Load("name: scans\n");
      t["scan"]["type"] = type;
      if (quick) {  // only the section of the scan type: the other would be refused as unused
        t["scan"]["nside"] = 64;
        if (std::string(type) == "grid") t["scan"]["grid"]["lines"] = 16;
        else t["scan"]["circles"]["count"] = 8;
      }
      const exp::RunSpec rs = exp::parse_experiment(t, "bench", MAPMAKER_SOURCE_ROOT).runs.at(0);
      sim::Scan sc;
      const bench::Timing tg = bench::time_median([&] { sc = exp::make_scan(rs.scan); }, std::max(1, settings.repeats / 3));
      const double ns_scan = static_cast<double>(sc.n_samples());
      std::vector<sim::NoiseParams> nps(sc.n_intervals(), {rs.noise.sigma2_k2, rs.noise.fknee_hz, rs.scan.sample_rate_hz});
      std::vector<double> tod(sc.n_samples(), 0.0);
      const std::string v = std::string(type) + " intervals=" + std::to_string(sc.n_intervals());
      rows.push_back({"scan generation (pointing)", v, 1, sc.n_samples(), tg.median_s / ns_scan * 1e9, "", 0});
      for (int threads : {1, 2}) {  // the draws and the spectrum's scaling are threaded (sim/noise.hpp)
        const bench::Timing tn = bench::time_median([&] { sim::add_noise(tod, sc, nps, 1, 0, 1.0, threads); },
                                                    std::max(1, settings.repeats / 3));
        rows.push_back({"noise generation", v, threads, sc.n_samples(), tn.median_s / ns_scan * 1e9, "", 0});
      }
      rows.push_back({"simulated data held (pixel, angle, TOD)", std::string(type) + " bytes per sample", 1,
                      sc.n_samples(),
                      static_cast<double>(sc.pixels.capacity() * 8 + sc.psi_rad.capacity() * 8 + tod.size() * 8) / ns_scan,
                      "", 0});
    }
    rows.push_back({"resident before assembly", "bytes per sample", 1, n, rss_before / static_cast<double>(n), "", 0});
    rows.push_back({"peak RSS", "bytes per sample", 1, n, bench::peak_rss_bytes() / static_cast<double>(n), "", 0});

    if (want("memory")) {
      const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
      for (auto& r : bench::memory_rows({(self.parent_path() / "mapmaker").string(), MAPMAKER_MPIEXEC,
                                         out + "/memory_runs", quick}))
        rows.push_back(r);
    }

    exp::TsvTable table({"kernel", "variant", "processes", "threads", "samples", "ns_per_sample", "floor",
                         "floor_ns_per_sample", "ratio_to_floor", "median_of", "fft_planning", "commit", "flags"});
    std::ostringstream noise_dat;
    bool noise_rows = false;
    noise_dat << "lambda_t\tns_per_sample\tfloor_ns_per_sample\n";
    std::printf("%-34s %-28s %4s %12s %12s %8s\n", "kernel", "variant", "thr", "ns/sample", "floor", "ratio");
    for (const auto& r : rows) {
      const double ratio = r.floor_ns_per_sample > 0 ? r.ns_per_sample / r.floor_ns_per_sample : 0;
      table.add({r.kernel, r.variant, std::to_string(r.processes), std::to_string(r.threads), std::to_string(r.samples),
                 exp::fmt_double(r.ns_per_sample), r.floor_name, exp::fmt_double(r.floor_ns_per_sample),
                 ratio > 0 ? exp::fmt_double(ratio) : "", std::to_string(settings.repeats),
                 to_string(settings.planning), MAPMAKER_COMMIT, MAPMAKER_FLAGS});
      std::printf("%-34s %-28s %4d %12.3f %12.3f %8.2f\n", r.kernel.c_str(), r.variant.c_str(), r.threads,
                  r.ns_per_sample, r.floor_ns_per_sample, ratio);
      if (r.kernel == "N^-1 y") {
        noise_rows = true;
        noise_dat << r.variant.substr(9, r.variant.find(' ') - 9) << "\t" << r.ns_per_sample << "\t"
                  << r.floor_ns_per_sample << "\n";
      }
    }
    table.write(out + "/bench.tsv");
    exp::write_file_atomically(out + "/bench_noise.tsv", noise_dat.str());
    if (noise_rows && plots::gnuplot_available()) {  // --only without noise: nothing to plot
      std::ostringstream gp;
      gp << "set encoding utf8\nset terminal pngcairo size 900,600 font 'Sans,11'\nset output 'bench_noise.png'\n"
         << "set title " << plots::quote(std::string("N⁻¹ y on ") + std::to_string(n) + " samples, commit " +
                                         MAPMAKER_COMMIT) << " noenhanced\n"
         << "set xlabel 'λ_T (samples)'\nset ylabel 'ns per sample'\nset logscale x 2\nset format x '2^{%L}'\n"
         << "set grid\nset key top left\nset datafile separator '\\t'\n"
         << "plot 'bench_noise.tsv' skip 1 using 1:2 with linespoints lw 2 title 'N⁻¹ y (overlap-save)', "
         << "'' skip 1 using 1:3 with linespoints lw 2 dt 2 title 'its FFT pairs alone'\n";
      plots::run_gnuplot(out + "/bench_noise.gp", gp.str());
    }
    std::printf("wrote %s/bench.tsv (commit %s)\n", out.c_str(), MAPMAKER_COMMIT);
  } catch (const std::exception& e) {
    std::cerr << "mapmaker-bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
