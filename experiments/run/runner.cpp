#include "experiments/run/runner.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>

#include "experiments/io/fault_injection.hpp"
#include "experiments/io/file_digest.hpp"
#include "experiments/io/fits_maps.hpp"
#include "experiments/io/folder_lock.hpp"
#include "experiments/io/output_files.hpp"
#include "experiments/io/output_staging.hpp"
#include "experiments/io/problem_import.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/build_commit.hpp"
#include "experiments/run/map_products.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/run/memory_guard.hpp"
#include "experiments/run/memory_phases.hpp"
#include "experiments/run/peak_memory.hpp"
#include "experiments/run/preconditioner_setup.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/progress.hpp"
#include "experiments/run/run_data.hpp"
#include "experiments/run/run_journal.hpp"
#include "experiments/run/scan_coverage.hpp"
#include "experiments/run/sky_cache.hpp"
#include "experiments/run/timed_preconditioner.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"
#include "experiments/spec/spec_hash.hpp"
#include "plots/gnuplot.hpp"
#include "plots/healpix_image.hpp"
#include "sim/cmb_sky.hpp"
#include "sim/grid_scan.hpp"
#include "sim/observation.hpp"
#include "solver/clock.hpp"
#include "solver/deflated_restart.hpp"
#include "solver/pixel_runs.hpp"
#include "solver/ritz.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

// RMS over the solved pixels (all processes, each pixel once) of the
// difference d = a − b, μK: I after removing its mean, and sqrt((Q² + U²)/2).
// The I mean is removed because 1/f noise leaves the map's monopole almost
// unconstrained (A 1_I ≈ 0, the paper's eq. 10): an offset says nothing about
// the map.
std::pair<double, double> rms_difference_uk(const PixelDomain& dom, std::span<const double> a,
                                            std::span<const double> b) {
  const auto ns = static_cast<std::size_t>(dom.n_stokes());
  const std::size_t np = dom.n_pixels();
  std::vector<double> di(np * ns, 0.0), dqu(np * ns, 0.0), ones(np * ns, 0.0);
  for (std::size_t p = 0; p < np; ++p) {
    di[p * ns] = a[p * ns] - b[p * ns];
    ones[p * ns] = 1.0;
    for (std::size_t k = 1; k < ns; ++k) dqu[p * ns + k] = a[p * ns + k] - b[p * ns + k];
  }
  const auto [sum_i, n] = dom.dot2(di, ones, ones, ones);
  const double mean_i = sum_i / n;
  for (std::size_t p = 0; p < np; ++p) di[p * ns] -= mean_i;
  const auto [ei, equ] = dom.dot2(di, di, dqu, dqu);
  return {1e6 * std::sqrt(ei / n), ns == 3 ? 1e6 * std::sqrt(0.5 * equ / n) : std::nan("")};
}

std::string join_values(const std::vector<double>& v, std::size_t most) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < most; ++i) {
    if (i) s += ',';
    s += fmt_double(v[i]);
  }
  if (v.size() > most) s += ",...";
  return s.empty() ? "-" : s;
}

// The detail column: why a run fell back or stopped short, "-" when neither.
// One TSV cell: tabs and line breaks become spaces.
std::string detail_text(const std::string& fallback, const std::string& stop_detail) {
  std::string s = fallback;
  if (!stop_detail.empty()) s += (s.empty() ? "" : "; ") + stop_detail;
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s.empty() ? "-" : s;
}

// Extreme Ritz values of M A after `steps` Arnoldi steps from b: the 20
// smallest and largest go to the table; returns their ratio (κ estimate).
double spectrum_study(const Problem& pb, const Preconditioner& m, std::span<const double> b, int steps, int solve_id,
                      TsvTable& table) {
  const RitzSpace rs =
      arnoldi_ritz(*pb.a, m, b, *pb.domain, 0.0, steps, {-std::numeric_limits<double>::infinity(), 0});
  const auto& v = rs.all_values;
  const std::size_t most = std::min<std::size_t>(20, v.size());
  for (std::size_t i = 0; i < most; ++i) {
    table.add({std::to_string(solve_id), "smallest", std::to_string(i + 1), fmt_double(v[i])});
    table.add({std::to_string(solve_id), "largest", std::to_string(i + 1), fmt_double(v[v.size() - 1 - i])});
  }
  return v.back() / v.front();
}

// output.maps with output.plots: PNGs of I for one solve, in μK, drawn by process 0:
// the input sky at the solved pixels, the solved map and their difference. The
// mean of the difference over the solved pixels is taken out of the last two,
// because 1/f noise leaves the I monopole almost unconstrained (as in
// map_err_i_uk, which is the RMS of the difference map drawn). The FITS file
// keeps the solution as solved. Files: <tag>_{input,map,residual}_i.png. solved_i: (12 nside²), NaN outside the solved
// pixels; input_i: (12 nside²), the pixelised input sky.
std::vector<std::string> draw_map_pngs(const fs::path& dir, const std::string& tag, const std::vector<double>& solved_i,
                                       const std::vector<double>& input_i, const std::string& label) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < solved_i.size(); ++s)
    if (std::isfinite(solved_i[s])) {
      sum += solved_i[s] - input_i[s];
      ++n;
    }
  const double offset = n > 0 ? sum / static_cast<double>(n) : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> in(solved_i.size(), nan), sol(solved_i.size(), nan), diff(solved_i.size(), nan);
  for (std::size_t s = 0; s < solved_i.size(); ++s)
    if (std::isfinite(solved_i[s])) {
      in[s] = 1e6 * input_i[s];
      sol[s] = 1e6 * (solved_i[s] - offset);
      diff[s] = sol[s] - in[s];
    }
  const std::vector<std::pair<std::string, std::string>> views{
      {"_input_i.png", "input sky I at the solved pixels (" + label + ")"},
      {"_map_i.png", "solved map I, mean offset removed (" + label + ")"},
      {"_residual_i.png", "solved − input I, mean removed (" + label + ")"}};
  const std::vector<const std::vector<double>*> maps{&in, &sol, &diff};  // 600 px wide: three per solve
  // Drawn in a temporary folder and renamed into dir, so dir never holds a
  // PNG cut short (a killed writer's folder is removed by the next one).
  const fs::path drawing = temporary_path((dir / "drawing").string());
  remove_output(drawing.string());
  if (const int injected = fault_point("mkdir", drawing.string()); injected != 0)
    fail_output("create the folder", drawing.string(), injected);
  std::error_code ec;
  fs::create_directory(drawing, ec);
  if (ec) fail_output("create the folder", drawing.string(), ec.value());
  std::vector<std::string> written;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const std::string png = tag + views[v].first;
    if (const int injected = fault_point("plot", (drawing / png).string()); injected != 0)
      fail_output("draw", (drawing / png).string(), injected);
    plots::render_healpix_map(*maps[v], (drawing / png).string(), {views[v].second, "μK", false, 600});
    rename_output((drawing / png).string(), (dir / png).string());
    written.push_back(png);
  }
  remove_output(drawing.string());
  return written;
}

}  // namespace

const std::vector<std::string>& run_columns() {
  static const std::vector<std::string> c{
      "run",          "case",         "scan",           "polariser",        "preconditioner",  "coarse_space",
      "variant",      "dim_z",        "eps_tol",        "lambda_t",         "fknee_hz",        "intervals",
      "ranks",        "threads",      "samples",        "pixels",           "excluded_pixels", "realisation",
      "iterations",   "converged",    "reason",         "rel_residual",     "true_rel_residual", "map_err_i_uk",
      "map_err_qu_uk", "ref_err_uk",  "sim_s",          "setup_s",          "coarse_setup_s",  "setup_a_products",
      "setup_amortised_s", "solve_s", "iter_s",         "depoint_ms",       "noise_ms",       "point_ms",
      "reduce_ms",    "precond_ms",   "ritz_values",    "ritz_residuals",   "kappa",          "label",
      // Appended (scripts read the columns above by position): why a run fell
      // back or stopped short, and the coarse set-up split into its parts.
      "detail",       "prior_s",      "ritz_s",         "az_s",             "factor_s",        "correction_s",
      // The run's peak resident memory (largest over processes) and check's estimate of it, MiB.
      "peak_rss_mib", "estimate_mib",
      // The peak of each phase of the run, "sky=…;scan=…;noise=…;…" in MiB (memory_phases.hpp).
      "peak_phases_mib",
      // The peak less the shared libraries' pages (MemoryPhases::private_peak), largest over processes, MiB.
      "peak_private_mib",
      // Two-level: how C and a dense Z were held and why, the coarse gain γ, how often
      // A-DEF2's Zᵀ r = 0 was restored and the largest ‖Qᵀr‖/‖r‖ left (docs/two_level.md).
      "coarse_storage", "storage_reason", "coarse_gain", "restorations", "max_coarse_drift",
      // Two-level: which columns Z has (hit_fractions or binned a priori, ritz a posteriori).
      "coarse_columns",
      // The regime the scan ran in (the sampling rate, the speed along a line or
      // circle, the circles' layout) and the commit of the build that made the run.
      "sample_rate_hz", "scan_speed_deg_s", "layout", "commit"};
  return c;
}

namespace {

// The label of solve k of a run: the run's, with the realisation in a Monte-Carlo series.
std::string solve_label(const RunSpec& run, std::size_t k) {
  if (run.noise.realisations <= 1) return run.label;
  return run.label + " r=" + std::to_string(run.noise.realisation + static_cast<uint64_t>(k));
}

// File prefix of solve k's map PNGs in the journal folder.
std::string map_png_tag(const std::string& hash, std::size_t k) { return hash + ".map" + std::to_string(k); }

// The solve's progress, then the interrupt check (RunnerOptions::check_interrupt).
class InterruptibleProgress final : public IterationObserver {
 public:
  InterruptibleProgress(IterationObserver& inner, const std::function<void()>& check) : inner_(inner), check_(check) {}
  void on_iteration(int iteration, double rel_residual) override {
    inner_.on_iteration(iteration, rel_residual);
    if (check_) check_();
  }

 private:
  IterationObserver& inner_;
  const std::function<void()>& check_;
};

struct RunContext {
  const ExperimentSpec& spec;
  const RunnerOptions& options;
  const Communicator& comm;
  const std::string& dir;
  SkyCache& skies;
  bool draw_maps;  // output.maps with plots, and gnuplot found
};

// Whether the run after `run` in the sweep simulates from the same sky (the
// cache's key), which is then kept for it: synthesising it again would cost
// more than holding it. Imports read their sky per run, in blocks.
bool next_run_shares_sky(const ExperimentSpec& spec, const RunSpec& run) {
  const auto i = static_cast<std::size_t>(&run - spec.runs.data());
  if (i + 1 >= spec.runs.size()) return false;
  const RunSpec& next = spec.runs[i + 1];
  return !run.input.enabled() && !next.input.enabled() &&
         SkyCache::key(next.sky, next.scan.nside) == SkyCache::key(run.sky, run.scan.nside);
}

// Position of a column in run_columns().
std::size_t column_of(const char* name) {
  const auto& c = run_columns();
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

// The largest finite value of v (NaN if none).
double largest_finite(const std::vector<double>& v) {
  double m = std::nan("");
  for (double d : v)
    if (std::isfinite(d) && !(d <= m)) m = d;
  return m;
}

// runs.tsv's two-level columns from coarse_storage on: how C was held and
// why, the coarse gain, the deflation guard's restorations and largest
// drift (docs/two_level.md, "In finite precision"), Z's columns.
std::vector<std::string> coarse_cells(const PreconditionerSetup& pre, const SolveResult& res, bool two_level) {
  const bool guarded = !res.invariant_drift.empty();
  return {two_level ? pre.storage : "-", two_level ? pre.storage_reason : "-",
          two_level ? fmt_double(pre.coarse_gain) : "-", guarded ? std::to_string(res.restorations) : "-",
          guarded ? fmt_double(largest_finite(res.invariant_drift)) : "-", two_level ? pre.coarse_columns : "-"};
}

// runs.tsv's regime and provenance cells (from sample_rate_hz on): an import
// has no scan of its own, so only the commit.
std::vector<std::string> regime_cells(const RunSpec& run, bool imported) {
  if (imported) return {"-", "-", "-", build_commit()};
  const ScanSpec& sc = run.scan;
  const bool grid = sc.type == "grid";
  const double speed = grid ? sc.grid.scan_speed_deg_s
                            : sim::circle_length_deg(sc.circles.radius_deg) * sc.sample_rate_hz /
                                  static_cast<double>(sc.circles.samples_per_revolution);
  const std::string layout = grid ? "-" : sc.circles.layout == sim::CircleLayout::consecutive ? "consecutive" : "spread";
  return {fmt_double(sc.sample_rate_hz), fmt_double(speed), layout, build_commit()};
}

// Solve x's map, with its products under output.products, into the journal
// as `path`, and its plots beside it (tag) where drawn; returns the file's
// digest on the writer, "" elsewhere. Collective: every process contributes
// its pixels, a chunk at a time (fits_maps.hpp), so no full-sky copy is made
// but the I map the plots need.
std::string write_run_map(const RunContext& cx, const RunSpec& run, const Problem& pb, std::span<const double> x,
                          std::span<const double> binned_b, const std::string& path, const std::string& tag,
                          const std::vector<double>& input_i, const std::string& label) {
  const bool writer = cx.comm.rank() == 0;
  const auto ns = static_cast<std::size_t>(pb.domain->n_stokes());
  MapProducts extras;
  ProductFile file{{.nside = run.scan.nside, .units = "K_CMB", .columns = ns}, {{x, ns}}};
  if (cx.spec.output.products) {
    extras = map_products(pb, binned_b);
    file = product_file(pb, x, extras, run.scan.nside);
  }
  if (writer) fs::create_directories(fs::path(path).parent_path());
  std::vector<double> map_i;  // the full-sky I, for the map plots only
  write_solved_pixels_fits(path, file.header, *pb.domain, file.sources, writer, cx.draw_maps ? &map_i : nullptr);
  if (!writer) return "";
  // Drawn beside the journal's map, copied with it under the run's number.
  if (cx.draw_maps) draw_map_pngs(fs::path(path).parent_path(), tag, map_i, input_i, label);
  return file_digest(path);
}

// Simulates and solves one run; returns what it adds to the outputs (maps
// already written, beside its journal entry, by each group's process 0). imported: for an
// import, what its arrays turned out to hold (for the memory estimate), set
// once its problem is assembled.
RunRecord solve_run(const RunSpec& run, const RunContext& cx, const std::string& hash, MemoryPhases& phases,
                    std::optional<ImportCounts>& imported_counts) {
  const ExperimentSpec& spec = cx.spec;
  const Communicator& comm = cx.comm;
  const bool writer = comm.rank() == 0;
  const int n_runs = static_cast<int>(spec.runs.size());
  RunRecord rec;
  const SolverSpec& sv = run.solver;
  const bool posterior = sv.coarse_space == "a_posteriori" || sv.coarse_space == "a_posteriori_cg";
  const int n_rhs = run.noise.realisations;
  // Monte-Carlo with a_posteriori_cg: the first solve (M_BD) yields Z_D for the others.
  const bool cg_from_first = sv.coarse_space == "a_posteriori_cg" && n_rhs > 1;
  // a_posteriori_restart: each solve harvests its own Z_D (deflated_restart.hpp).
  const bool restart = sv.preconditioner == "two_level" && sv.coarse_space == "a_posteriori_restart";

  // The map error needs the input sky only at this process's solved pixels,
  // and the map plots (process 0) its I map: only these are kept (issue 17).
  // An import brings its own sky, read in blocks once its arrays are assembled
  // into the problem and freed; a simulated sky is freed once no coming run
  // of the sweep needs it.
  const bool imported = run.input.enabled();
  // Under MPI only process 0 synthesises and holds the sky; the others get
  // their pixels' values from it (sky_at_pixels.hpp). A synthesis that fails
  // there fails the run on every process alike.
  const SkyHolders holders = comm.size() > 1 ? SkyHolders::first_process : SkyHolders::every_process;
  static const sim::SkyMaps no_sky;
  const sim::SkyMaps* held_sky = &no_sky;
  if (!imported)
    all_fail_alike(comm, [&] {
      if (holders == SkyHolders::every_process || writer) held_sky = &cx.skies.get(run.sky, run.scan.nside);
    });
  const sim::SkyMaps& run_sky = *held_sky;
  if (!imported) phases.end_phase("sky");  // synthesised above unless the run before left it
  std::vector<double> truth, input_i;  // (n_pixels × n_stokes) and (12 nside²), or empty
  // The simulation keeps the sky at its pixels: the full maps go as soon as
  // the signal is made, unless the next run of the sweep simulates from them
  // (the I map stays for the map plots).
  const auto sky_used = [&] {
    if (cx.draw_maps) input_i = run_sky.i;
    if (!next_run_shares_sky(spec, run)) cx.skies.release();
  };
  RunData data = prepare_run(run, run_sky, comm, posterior && !cg_from_first, &phases, sky_used, holders);
  Problem& pb = data.pb;
  if (imported) {
    double runs = static_cast<double>(PixelRuns::count(pb.pointing->pixel_index()));
    comm.allreduce_sum(std::span<double>(&runs, 1));
    imported_counts = ImportCounts{pb.observed_pixels, pb.pointing->n_stokes() != 3 || pb.pointing->weights_in_table(),
                                   static_cast<std::size_t>(runs)};
    InputSkyAtPixels sky = read_input_sky(run.input, pb.domain->sky_pixels(), cx.draw_maps);
    truth = std::move(sky.at_pixels);
    input_i = std::move(sky.i);
  } else {
    truth = std::move(data.truth);
  }
  if (pb.flagged_samples > 0)
    spdlog::info("run {}: {} of {} samples flagged ({:.2f} %): they take no part in the solution", run.index,
                 pb.flagged_samples, data.samples,
                 100.0 * static_cast<double>(pb.flagged_samples) / static_cast<double>(std::max<std::size_t>(1, data.samples)));
  if (const MarginalSamples& ms = pb.a->marginal(); !ms.empty())
    spdlog::info("run {}: {} samples with no pixel (flagged or in excluded pixels) marginalised on {} interval(s) of "
                 "this process, their N⁻¹ factors {:.1f} MiB", run.index, ms.samples(), ms.n_slots(),
                 ms.factor_bytes() / (1024.0 * 1024.0));
  if (pb.excluded_pixels > 0) {
    const double percent = 100.0 * static_cast<double>(pb.excluded_pixels) / static_cast<double>(pb.observed_pixels);
    if (percent > kExcludedWarnPercent)
      spdlog::warn("run {}: {}", run.index,
                   excluded_pixels_warning(pb.excluded_pixels, pb.observed_pixels, sv.rcond_threshold));
    else
      spdlog::info("run {}: excluded {} of {} observed pixels ({:.2f} %, rcond < {})", run.index, pb.excluded_pixels,
                   pb.observed_pixels, percent, sv.rcond_threshold);
  }

  PreconditionerSetup pre;
  if (!cg_from_first) {
    pre = setup_preconditioner(pb, sv, data.prior_b);
    if (pre.dim_z > 0)
      spdlog::info("run {}: coarse space {} of dimension {} in {:.2f} s ({:.1f} A-products)", run.index,
                   pre.coarse_space, pre.dim_z, pre.setup_s, pre.a_products);
  }
  phases.end_phase("coarse");
  const StoppingCriterion stop{sv.tolerance, sv.max_iterations, sv.stagnation_window};

  for (int k = 0; k < n_rhs; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const bool bd_first = cg_from_first && k == 0;
    const std::string label = solve_label(run, ks);
    const auto t_solve = std::chrono::steady_clock::now();
    ProgressLine line(writer ? cx.options.progress : ProgressMode::off, run.index, n_runs, label, sv.tolerance,
                      sv.max_iterations);
    InterruptibleProgress progress(line, cx.options.check_interrupt);
    PcgOptions popt;
    const bool keep_vectors = bd_first && sv.prior_vectors == "kept";  // else regenerated in the set-up
    popt.keep_lanczos_vectors = keep_vectors;
    popt.keep_lanczos_products = keep_vectors && sv.az_from_krylov;
    std::vector<double> x0;  // the deflated start: Zᵀ r₀ = 0 (docs/two_level.md)
    if (!bd_first && pre.two_level && sv.start == "deflated") {
      x0 = pre.two_level->deflated_start(data.bs[ks]);
      popt.x0 = x0;
      popt.invariant = pre.guard.get();  // A-DEF2: Zᵀ r = 0 held to round-off
    }
    // A restarted solve starts from M_BD each time (pre then only reports
    // the previous restart's harvest and holds no preconditioner).
    const Preconditioner& m = bd_first || restart ? static_cast<const Preconditioner&>(*pb.bd) : *pre.m;
    // The per-iteration breakdown (paper figure 10): A·x's parts and M's application.
    const TimedPreconditioner timed(m);
    pb.a->set_timing(true);
    const ProductTimings before = pb.a->timings();
    SolveResult res;
    if (restart) {
      const RestartOptions ro{sv.harvest_iterations, {sv.eps_tol, static_cast<std::size_t>(sv.rank)},
                              sv.variant == "adef1" ? DeflationVariant::adef1 : DeflationVariant::adef2,
                              coarse_storage_from_string(sv.coarse_storage)};
      RestartResult rr = deflated_restart_pcg(*pb.a, *pb.bd, data.bs[ks], stop, ro, &progress);
      res = std::move(rr.solve);
      pre = restart_setup(rr);
      if (rr.restarted)
        spdlog::info("run {}: restarted after {} M_BD iterations with a coarse space of dimension {} ({:.2f} s)",
                     run.index, rr.harvest_iterations, rr.dim_z, pre.setup_s);
      if (!rr.fallback.empty()) spdlog::warn("run {}: {}", run.index, rr.fallback);
    } else {
      res = pcg(*pb.a, timed, data.bs[ks], *pb.domain, stop, &progress, popt);
    }
    const double solve_s = seconds_since(t_solve);
    pb.a->set_timing(false);
    const ProductTimings& after = pb.a->timings();
    const double products = static_cast<double>(std::max<std::size_t>(1, after.products - before.products));
    auto per_product_ms = [&](double a, double b) { return fmt_double(1e3 * (a - b) / products); };
    if (bd_first) {
      pre = setup_preconditioner(pb, sv, data.bs[ks], &res);
      spdlog::info("run {}: coarse space a_posteriori_cg of dimension {} from the first solve, {:.2f} s", run.index,
                   pre.dim_z, pre.setup_s);
    }
    double ref_err = std::nan("");
    if (sv.reference_tolerance > 0) {
      const auto ref = pcg(*pb.a, *pb.bd, data.bs[ks], *pb.domain, {sv.reference_tolerance, 20 * sv.max_iterations});
      if (!ref.converged()) spdlog::warn("run {}: the reference solve did not reach {}", run.index, sv.reference_tolerance);
      const auto [ri, rqu] = rms_difference_uk(*pb.domain, res.x, ref.x);
      ref_err = pb.domain->n_stokes() == 3 ? std::sqrt((ri * ri + 2 * rqu * rqu) / 3) : ri;
    }
    SolveRecord out;
    // Figure 1: extreme Ritz values of M A for the preconditioner this solve used.
    double kappa = std::nan("");
    if (spec.output.spectrum_steps > 0 && k == 0) {
      TsvTable spectrum({"run", "which", "index", "value"});
      kappa = spectrum_study(pb, m, data.bs[0], spec.output.spectrum_steps, 0, spectrum);
      spdlog::info("run {}: condition number of M A about {:.3e} ({} Arnoldi steps)", run.index, kappa,
                   spec.output.spectrum_steps);
      for (const auto& row : spectrum.rows()) out.spectrum.push_back({row[1], row[2], row[3]});
      char kap[32];
      std::snprintf(kap, sizeof kap, "%.3g", kappa);
      out.kappa = kap;
    }
    if (spec.output.maps)
      out.map_digest = write_run_map(cx, run, pb, res.x, data.binned_bs[ks], journal_map_path(cx.dir, hash, ks),
                                     map_png_tag(hash, ks), input_i, label);
    const auto [err_i, err_qu] = rms_difference_uk(*pb.domain, res.x, truth);
    const double iter_s = res.iterations > 0 ? solve_s / (res.iterations + 1) : 0.0;  // +1: the final true residual
    spdlog::info("run {}: {} after {} iterations, residual {:.3e} (true {:.3e}), {:.2f} s, map error I {:.3f} uK",
                 run.index, to_string(res.reason), res.iterations, res.rel_residual.back(), res.true_rel_residual,
                 solve_s, err_i);
    if (!res.converged())
      spdlog::warn("run {} ({}) did not converge: {}: {}", run.index, label, to_string(res.reason), res.detail);
    else if (!res.detail.empty())
      spdlog::warn("run {} ({}): {}", run.index, label, res.detail);
    const bool two_level = !bd_first && pre.dim_z > 0;
    const double setup_s = data.operators_s + pre.setup_s;
    // An imported problem has no scan type, polariser or knee frequency: "-" (its scan column says input).
    out.row = {"", imported ? "-" : case_of(run.scan.type), imported ? "input" : run.scan.type,
               imported ? "-" : sim::to_string(run.scan.polariser),
               restart && two_level ? std::string("two_level") : m.name(), two_level ? pre.coarse_space : "none", two_level ? sv.variant : "-",
               std::to_string(two_level ? pre.dim_z : 0), posterior || restart ? fmt_double(sv.eps_tol) : "-",
               std::to_string(sv.lambda_t), imported ? "-" : join_values(run.noise.fknee_list, 8),
               std::to_string(data.intervals),
               std::to_string(comm.size()), std::to_string(sv.threads), std::to_string(data.samples),
               std::to_string(pb.domain->n_global_pixels()), std::to_string(pb.excluded_pixels),
               std::to_string(run.noise.realisation + static_cast<uint64_t>(k)), std::to_string(res.iterations),
               res.converged() ? "true" : "false", to_string(res.reason), fmt_double(res.rel_residual.back()),
               fmt_double(res.true_rel_residual), fmt_double(err_i), fmt_double(err_qu), fmt_double(ref_err),
               fmt_seconds(data.sim_s), fmt_seconds(setup_s), fmt_seconds(pre.setup_s), fmt_double(pre.a_products),
               fmt_seconds(setup_s / n_rhs), fmt_seconds(solve_s), fmt_double(iter_s),
               per_product_ms(after.depoint_s, before.depoint_s), per_product_ms(after.fft_s, before.fft_s),
               per_product_ms(after.point_s, before.point_s), per_product_ms(after.reduce_s, before.reduce_s),
               restart ? "nan" : fmt_double(1e3 * timed.seconds() / std::max(1, timed.applications())),
               two_level ? join_values(pre.ritz_values, 8) : "-", two_level ? join_values(pre.ritz_residuals, 8) : "-",
               fmt_double(kappa), label, detail_text(pre.fallback, res.detail), fmt_seconds(pre.prior_s),
               fmt_seconds(pre.ritz_s), fmt_seconds(pre.az_s), fmt_seconds(pre.factor_s), fmt_seconds(pre.correction_s)};
    // The memory columns between, filled in by the caller (record_memory).
    out.row.resize(column_of("coarse_storage"), "-");
    const auto coarse = coarse_cells(pre, res, two_level);
    out.row.insert(out.row.end(), coarse.begin(), coarse.end());
    const auto regime = regime_cells(run, imported);
    out.row.insert(out.row.end(), regime.begin(), regime.end());
    for (double r : res.rel_residual) out.history.push_back(fmt_double(r));
    for (double d : res.invariant_drift) out.coarse_drift.push_back(fmt_double(d));
    rec.solves.push_back(std::move(out));
  }
  phases.end_phase("solve");
  return rec;
}

// The largest of every process's value (collective).
double largest_over_processes(double v, const Communicator& comm) {
  const std::array<int64_t, 1> mine{static_cast<int64_t>(v)};
  const auto all = comm.allgather(mine);
  return static_cast<double>(*std::max_element(all.begin(), all.end()));
}

// Fills the memory columns of every solve of a run: measured peak and its
// private part (0: not known here, written "-"), check's estimate and the
// peak of each phase.
void record_memory(RunRecord& rec, double peak_bytes, double private_bytes, double estimate_bytes,
                   const std::string& phases) {
  constexpr double mib = 1024.0 * 1024.0;
  const std::size_t peak_col = column_of("peak_rss_mib"), estimate_col = column_of("estimate_mib"),
                    phases_col = column_of("peak_phases_mib"), private_col = column_of("peak_private_mib");
  for (auto& s : rec.solves) {
    s.row.resize(run_columns().size(), "-");
    s.row[peak_col] = peak_bytes > 0 ? fmt_double(std::round(peak_bytes / mib)) : "-";
    s.row[private_col] = private_bytes > 0 ? fmt_double(std::round(private_bytes / mib)) : "-";
    s.row[estimate_col] = fmt_double(std::round(estimate_bytes / mib));
    s.row[phases_col] = phases;
  }
}

// Whether a journalled run is a recorded failure (failure_record below).
bool records_failure(const RunRecord& rec) {
  return !rec.solves.empty() && rec.solves.front().row[column_of("reason")] == "error";
}

// The record of a run that failed: one row with reason "error" and the
// message as its detail, every measurement "-".
RunRecord failure_record(const RunSpec& run, const std::string& message) {
  std::vector<std::string> row(run_columns().size(), "-");
  auto set = [&](const char* name, std::string value) { row[column_of(name)] = std::move(value); };
  const bool imported = run.input.enabled();
  set("case", imported ? "-" : case_of(run.scan.type));
  set("scan", imported ? "input" : run.scan.type);
  set("polariser", imported ? "-" : sim::to_string(run.scan.polariser));
  set("preconditioner", run.solver.preconditioner);
  set("coarse_space", run.solver.coarse_space);
  set("lambda_t", std::to_string(run.solver.lambda_t));
  set("realisation", std::to_string(run.noise.realisation));
  set("iterations", "0");
  set("converged", "false");
  set("reason", "error");
  set("label", run.label);
  set("detail", detail_text(message, ""));
  set("commit", build_commit());
  RunRecord rec;
  rec.solves.push_back({std::move(row), {}, {}, {}});
  return rec;
}

// The entry of this run in dir's journal with its maps intact, or nothing
// (why says why).
std::optional<RunRecord> usable_entry(const std::string& dir, const RunContext& cx, const std::string& hash,
                                      const std::string& text, std::string& why) {
  // Entries written before the regime columns are read with those cells "-".
  std::optional<RunRecord> rec =
      read_journal_entry(dir, hash, text, run_columns().size(), column_of("sample_rate_hz"), why);
  if (!rec || !cx.spec.output.maps || records_failure(*rec)) return rec;
  for (std::size_t k = 0; k < rec->solves.size(); ++k) {
    const std::string map = journal_map_path(dir, hash, k);
    if (!fs::exists(map)) {
      why = "its map " + map + " is missing";
      return std::nullopt;
    }
    if (const std::string& want = rec->solves[k].map_digest; want.empty() || file_digest(map) != want) {
      why = "its map " + map +
            (want.empty() ? " has no digest in the entry" : " does not match the entry's digest (cut short or rewritten)");
      return std::nullopt;
    }
  }
  return rec;
}

// Copies the entry of run `hash` (its maps and map plots first, the entry
// last, each atomically) from one result folder's journal into another's:
// a kill part-way leaves no entry, so the run is looked up again next time.
void adopt_entry(const std::string& from_dir, const std::string& to_dir, const std::string& hash) {
  const fs::path from = fs::path(from_dir) / "journal", to = fs::path(to_dir) / "journal";
  const std::string entry = hash + ".tsv";
  for (const auto& f : fs::directory_iterator(from)) {
    const std::string name = f.path().filename().string();
    if (name != entry && name.rfind(hash + ".", 0) == 0) copy_file_atomically(f.path().string(), (to / name).string());
  }
  copy_file_atomically((from / entry).string(), (to / entry).string());
}

// Whether every process can skip this run: process 0 reads the journals (the
// output folder is its), the others learn its answer through one reduction.
// From this folder's own journal with --resume, else from a --reuse folder's,
// whose entry is then copied here.
std::optional<RunRecord> resumable(const RunSpec& run, const RunContext& cx, const std::string& hash,
                                   const std::string& text) {
  std::optional<RunRecord> rec;
  double found = 0;
  if (cx.comm.rank() == 0) {
    if (cx.options.resume) {
      std::string why;
      rec = usable_entry(cx.dir, cx, hash, text, why);
      if (rec && records_failure(*rec) && cx.options.retry_failed) {
        why = "it records a failure, and --retry-failed";
        rec.reset();
      }
      if (!rec && why != "no entry") spdlog::warn("run {}: journal entry not used ({}): solving again", run.index, why);
    }
    for (const std::string& other : cx.options.reuse_dirs) {
      if (rec) break;
      std::string why;
      rec = usable_entry(other, cx, hash, text, why);
      if (rec && records_failure(*rec)) rec.reset();  // a failure elsewhere is not this run's outcome
      if (!rec) continue;
      // Process 0 alone copies: a failure must not leave it out of the
      // reduction below, so the run is solved instead.
      try {
        adopt_entry(other, cx.dir, hash);
      } catch (const std::exception& e) {
        spdlog::warn("run {}: the same run is in {}, but its entry could not be copied ({}): solving it", run.index,
                     other, e.what());
        rec.reset();
        continue;
      }
      spdlog::info("run {}: the same run is in {}: its journal entry is taken (--reuse)", run.index, other);
    }
    found = rec ? 1 : 0;
  }
  cx.comm.allreduce_sum(std::span<double>(&found, 1));
  if (found > 0 && !rec) rec.emplace();  // on the other processes: skip, nothing to write
  return rec;
}

// Whether a file of the output folder belongs to a result, replaced with it:
// the tables, plots and maps, and the partial tables of a sweep in progress.
// Everything else (journal/, .lock, files put there by hand) is carried over.
bool is_result_file(const std::string& name) {
  static const std::array<const char*, 8> whole{"spec.yaml",   "runs.tsv",       "history.tsv", "spectrum.tsv",
                                                "convergence.png", "convergence.gp", "spectrum.png", "spectrum.gp"};
  for (const char* w : whole)
    if (name == w) return true;
  if (name.size() > 8 && name.compare(name.size() - 8, 8, ".partial") == 0) return true;
  // run<k>_map.fits and run<k>_{input,map,residual}_i.png
  std::size_t i = 3;
  if (name.compare(0, 3, "run") != 0) return false;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9') ++i;
  return i > 3 && i < name.size() && name[i] == '_';
}

}  // namespace

const std::vector<std::string>& run_table_columns() {
  static const std::vector<std::string> c = [] {
    auto v = run_columns();
    v.push_back("spec_hash");
    return v;
  }();
  return c;
}

// Every process reaches this point before any goes on.
void world_barrier(const Communicator& comm) {
  double token = 0;
  comm.allreduce_sum(std::span<double>(&token, 1));
}

// Solves one run on cx.comm and records its outcome, a failure included,
// with its memory (largest process) and identity.
RunRecord solve_and_record(const RunSpec& run, const RunContext& cx, const std::string& hash,
                           const std::string& text) {
  const Communicator& comm = cx.comm;
  const int n_runs = static_cast<int>(cx.spec.runs.size());
  spdlog::info("run {}/{}: {}", run.index, n_runs, run.label);
  // This process's: runs.tsv compares it with the largest process's peak.
  auto mem = estimate_memory(run, cx.spec.output, comm.size());
  spdlog::debug("run {}: {} samples, about {} at peak", run.index, mem.size.samples, human_bytes(mem.peak_bytes));
  MemoryPhases phases;  // resets the high-water mark: the run's peak is its own
  std::optional<ImportCounts> imported_counts;
  std::optional<RunRecord> rec;
  try {
    rec = solve_run(run, cx, hash, phases, imported_counts);
  } catch (const Interrupted&) {
    throw;  // asked to stop: no outcome of this run, the sweep ends
  } catch (const OutputError&) {
    throw;  // the output folder cannot be written: no run could be recorded, stop
  } catch (const CollectiveFailure& e) {  // every process failed alike: recorded as alone
    spdlog::error("run {}/{} ({}) failed: {}", run.index, n_runs, run.label, e.what());
    rec = failure_record(run, e.what());
  } catch (const std::exception& e) {
    if (comm.size() > 1) throw;  // see runner.hpp: every process stops
    spdlog::error("run {}/{} ({}) failed: {}", run.index, n_runs, run.label, e.what());
    rec = failure_record(run, e.what());
  }
  // An import's estimate from what it held, not from its manifest's bounds
  // (import_counts.hpp), as `check` counts it from the arrays.
  if (imported_counts) mem = estimate_memory(run, cx.spec.output, comm.size(), &*imported_counts);
  // A failed run's last phase never ended: the mark since its start counts too.
  const double peak = phases.known() ? std::max(phases.peak(), peak_rss_bytes()) : 0.0;
  const bool failed = records_failure(*rec);  // alike on every process (see above), as the gather needs
  const std::string by_phase = phases.known() && !failed ? phases.summary(comm) : "-";
  const double private_peak = phases.known() && !failed ? phases.private_peak() : 0.0;
  record_memory(*rec, peak > 0 ? largest_over_processes(peak, comm) : 0.0,
                largest_over_processes(private_peak, comm), mem.peak_bytes, by_phase);
  if (comm.rank() == 0 && by_phase != "-")
    spdlog::info("run {}/{}: peak memory by phase (MiB, largest process): {}", run.index, n_runs, by_phase);
  rec->spec_hash = hash;
  rec->spec_text = text;
  return std::move(*rec);
}

ExperimentOutputs run_experiment(const ExperimentSpec& spec, const RunnerOptions& options) {
  ExperimentOutputs out;
  const SerialCommunicator serial;
  const Communicator& comm = options.comm ? *options.comm : serial;
  const bool writer = comm.rank() == 0;  // every process computes, process 0 writes
  out.dir = options.out_dir.empty() ? (fs::path("results") / spec.name).string() : options.out_dir;
  // One writer per folder (folder_lock.hpp): process 0 writes, so it holds
  // the lock; the others learn of a refusal through one reduction.
  std::optional<FolderLock> lock;
  std::string lock_refused;
  double refused = 0;
  if (writer) {
    try {
      lock.emplace(FolderLock::acquire(out.dir, "run"));
    } catch (const ResourceError& e) {
      lock_refused = e.what();
      refused = 1;
    }
  }
  comm.allreduce_sum(std::span<double>(&refused, 1));
  if (refused > 0) throw ResourceError(writer ? lock_refused : out.dir + " is in use by another writer");
  if (writer) {
    // Holding the lock: what a killed writer left (staging folders, temporaries) is removed.
    StagedFolder::remove_stale_staging(out.dir);
    fs::create_directories(fs::path(out.dir) / "journal");
    try {
      remove_stale_temporaries((fs::path(out.dir) / "journal").string());
    } catch (const OutputError& e) {
      spdlog::warn("{} (left for the next writer to remove)", e.what());
    }
  }
  const fs::path dir(out.dir);
  out.runs_tsv = (dir / "runs.tsv").string();
  out.history_tsv = (dir / "history.tsv").string();
  out.spec_yaml = (dir / "spec.yaml").string();

  TsvTable runs(run_table_columns());
  TsvTable history({"run", "iter", "rel_residual", "coarse_drift"});
  TsvTable spectrum({"run", "which", "index", "value"});
  std::vector<std::pair<int, std::string>> spectrum_legend;
  SkyCache skies;
  const int n_runs = static_cast<int>(spec.runs.size());
  std::vector<std::pair<int, std::string>> legend;
  int solve_id = 0;
  // mpi.groups: the processes split into groups, each solving the runs
  // i ≡ its number (mod groups) on its own communicator; each group's process
  // 0 writes the journal entries and maps of its runs, and process 0 of all
  // builds the tables from the journal once every group is done.
  const int groups = spec.mpi_groups;
  if (groups > comm.size())
    throw SpecError(spec.source_file, "mpi.groups",
                    std::to_string(groups) + " groups on " + std::to_string(comm.size()) +
                        " process(es): at most one group per process (mpirun -np N with N >= mpi.groups)");
  const int my_group = comm.rank() * groups / comm.size();
  const std::unique_ptr<Communicator> group_comm = groups > 1 ? comm.split(my_group) : nullptr;
  const Communicator& gcomm = group_comm ? *group_comm : comm;
  const bool group_writer = gcomm.rank() == 0;
  if (groups > 1) world_barrier(comm);  // the journal folder exists before any group writes into it
  // The map PNGs are drawn as each solve ends (its map is not kept): ask for gnuplot once.
  bool draw_maps = group_writer && spec.output.maps && spec.output.plots;
  if (draw_maps && !plots::gnuplot_available()) {
    spdlog::warn("gnuplot not found: no map plots drawn");
    draw_maps = false;
  }
  const RunContext cx{spec, options, gcomm, out.dir, skies, draw_maps};
  const std::size_t converged_col = column_of("converged"), reason_col = column_of("reason"),
                    label_col = column_of("label"), detail_col = column_of("detail");
  // (journal file, its name in the result): the maps and map plots the result copies.
  std::vector<std::pair<std::string, std::string>> from_journal;

  // Into the tables (process 0 of all), numbered by their place in this sweep.
  auto tabulate = [&](const RunSpec& run, const RunRecord& rec, const std::string& hash) {
    for (std::size_t k = 0; k < rec.solves.size(); ++k) {
      ++solve_id;
      const SolveRecord& s = rec.solves[k];
      const std::string label = solve_label(run, k);
      std::vector<std::string> row = s.row;
      row[0] = std::to_string(solve_id);
      row[label_col] = label;
      row.push_back(hash);
      const bool failed = row[reason_col] == "error";  // nothing solved: no history, no map
      if (failed)
        out.failed.push_back("run " + std::to_string(solve_id) + " (" + label + "): " + row[detail_col]);
      else if (row[converged_col] != "true")
        out.not_converged.push_back("run " + std::to_string(solve_id) + " (" + label + "): " + row[reason_col]);
      runs.add(std::move(row));
      for (std::size_t i = 0; i < s.history.size(); ++i)
        history.add({std::to_string(solve_id), std::to_string(i), s.history[i],
                     i < s.coarse_drift.size() ? s.coarse_drift[i] : "-"});
      for (const auto& sp : s.spectrum) spectrum.add({std::to_string(solve_id), sp[0], sp[1], sp[2]});
      if (!s.kappa.empty()) spectrum_legend.emplace_back(solve_id, label + "  κ = " + s.kappa);
      if (failed) continue;
      legend.emplace_back(solve_id, label);
      if (spec.output.maps) {
        const std::string fits = "run" + std::to_string(solve_id) + "_map.fits";
        from_journal.emplace_back(journal_map_path(out.dir, hash, k), fits);
        out.map_fits.push_back((dir / fits).string());
      }
      if (spec.output.maps && spec.output.plots)
        for (const char* view : {"_input_i.png", "_map_i.png", "_residual_i.png"}) {
          const fs::path from = dir / "journal" / (map_png_tag(hash, k) + view);
          const std::string to = "run" + std::to_string(solve_id) + view;
          if (!fs::exists(from)) continue;  // a resumed run solved before its maps were drawn
          from_journal.emplace_back(from.string(), to);
          out.map_pngs.push_back((dir / to).string());
        }
    }
    runs.write(out.runs_tsv + ".partial");
    history.write(out.history_tsv + ".partial");
  };

  std::vector<std::optional<RunRecord>> records(spec.runs.size());  // the runs this process's group solved
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const RunSpec& run = spec.runs[i];
    if (static_cast<int>(i % static_cast<std::size_t>(groups)) != my_group) continue;
    if (options.check_interrupt) options.check_interrupt();
    const std::string text = canonical_run_text(run, spec.output);
    const std::string hash = spec_hash(run, spec.output);
    std::optional<RunRecord>& rec = records[i];
    if (options.resume || !options.reuse_dirs.empty()) rec = resumable(run, cx, hash, text);
    if (rec) {
      if (group_writer && records_failure(*rec))
        spdlog::warn("run {}/{}: {}: its recorded failure is taken from journal/{}.tsv (--retry-failed solves it "
                     "again)", run.index, n_runs, run.label, hash);
      else
        spdlog::info("run {}/{}: {}: resumed from journal/{}.tsv, skipped", run.index, n_runs, run.label, hash);
      ++out.resumed_runs;
    } else {
      rec = solve_and_record(run, cx, hash, text);
      if (group_writer) write_journal_entry(out.dir, *rec);  // the run is complete: --resume may skip it from now on
    }
    if (groups == 1) {  // into the tables now: a long sweep's runs.tsv.partial shows its progress
      if (writer) tabulate(run, *rec, hash);
      rec.reset();
    }
  }
  if (groups > 1) {
    world_barrier(comm);  // every group's entries are in the journal
    for (std::size_t i = 0; writer && i < spec.runs.size(); ++i) {
      const RunSpec& run = spec.runs[i];
      const std::string text = canonical_run_text(run, spec.output), hash = spec_hash(run, spec.output);
      if (!records[i]) {
        spdlog::info("run {}/{}: {}: solved by group {} of {}", run.index, n_runs, run.label,
                     i % static_cast<std::size_t>(groups), groups);
        std::string why;
        records[i] = usable_entry(out.dir, cx, hash, text, why);
        if (!records[i])
          throw std::runtime_error("run " + std::to_string(run.index) + ": the entry its group wrote cannot be read (" +
                                   why + ")");
      }
      tabulate(run, *records[i], hash);
    }
  }
  if ((options.resume || !options.reuse_dirs.empty()) && writer)
    spdlog::info("resume: {} of {} runs taken from the journal, {} solved", out.resumed_runs, n_runs,
                 n_runs - out.resumed_runs);
  if (!writer) return out;
  for (const auto& what : out.not_converged) spdlog::warn("not converged: {}", what);
  for (const auto& what : out.failed) spdlog::error("failed: {}", what);
  // The sweep is complete: its outputs are staged beside the folder and
  // swapped in together (output_staging.hpp), so the folder holds the previous
  // complete result until the new one is, whole.
  StagedFolder staged = StagedFolder::begin(out.dir);
  const fs::path stage(staged.path());
  write_file_atomically((stage / "spec.yaml").string(), spec.resolved_yaml + "\n");
  runs.write((stage / "runs.tsv").string());
  history.write((stage / "history.tsv").string());
  if (spectrum.size() > 0) spectrum.write((stage / "spectrum.tsv").string());
  for (const auto& [from, name] : from_journal) copy_file_atomically(from, (stage / name).string());

  if (spec.output.plots) {
    if (!plots::gnuplot_available()) {
      spdlog::warn("gnuplot not found: no plots drawn");
    } else {
      const std::string title = spec.name + (spec.description.empty() ? "" : ": " + spec.description);
      auto plot = [&](const std::string& gp, const std::string& script) {
        if (const int injected = fault_point("plot", (stage / gp).string()); injected != 0)
          fail_output("draw", (stage / gp).string(), injected);
        plots::run_gnuplot((stage / gp).string(), script);
      };
      // With every run failed there is nothing to draw, and gnuplot would
      // fail on an empty plot and hide the runs' own errors.
      if (history.size() == 0) {
        spdlog::warn("no run has a convergence history: no convergence plot");
      } else {
        plot("convergence.gp", plots::convergence_script("convergence.png", title, "history.tsv", legend));
        out.convergence_png = (dir / "convergence.png").string();
      }
      if (spectrum.size() > 0)
        plot("spectrum.gp", plots::spectrum_script("spectrum.png", title + " — 20 smallest and largest eigenvalues",
                                                   "spectrum.tsv", spectrum_legend));
    }
  }
  staged.carry_over([](const std::string& name) { return !is_result_file(name); });
  staged.publish();
  return out;
}

}  // namespace mm::exp
