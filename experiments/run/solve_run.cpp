#include "experiments/run/solve_run.hpp"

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
#include "experiments/io/output_files.hpp"
#include "experiments/io/problem_import.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/build_commit.hpp"
#include "experiments/run/map_products.hpp"
#include "experiments/run/memory_phases.hpp"
#include "experiments/run/preconditioner_setup.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/progress.hpp"
#include "experiments/run/run_data.hpp"
#include "experiments/run/run_maps.hpp"
#include "experiments/run/scan_coverage.hpp"
#include "experiments/run/sky_cache.hpp"
#include "experiments/run/timed_preconditioner.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "plots/healpix_image.hpp"
#include "sim/cmb_sky.hpp"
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

// What the log says of a run's assembled problem: its flagged samples, the
// samples marginalised on this process, the pixels the rcond cut excluded
// (a warning above kExcludedWarnPercent).
void log_problem(const RunSpec& run, const Problem& pb, std::size_t samples) {
  if (pb.flagged_samples > 0)
    spdlog::info("run {}: {} of {} samples flagged ({:.2f} %): they take no part in the solution", run.index,
                 pb.flagged_samples, samples,
                 100.0 * static_cast<double>(pb.flagged_samples) / static_cast<double>(std::max<std::size_t>(1, samples)));
  if (const MarginalSamples& ms = pb.a->marginal(); !ms.empty())
    spdlog::info("run {}: {} samples with no pixel (flagged or in excluded pixels) marginalised on {} interval(s) of "
                 "this process, their N⁻¹ factors {:.1f} MiB", run.index, ms.samples(), ms.n_slots(),
                 ms.factor_bytes() / (1024.0 * 1024.0));
  if (pb.excluded_pixels > 0) {
    const double percent = 100.0 * static_cast<double>(pb.excluded_pixels) / static_cast<double>(pb.observed_pixels);
    if (percent > kExcludedWarnPercent)
      spdlog::warn("run {}: {}", run.index,
                   excluded_pixels_warning(pb.excluded_pixels, pb.observed_pixels, run.solver.rcond_threshold));
    else
      spdlog::info("run {}: excluded {} of {} observed pixels ({:.2f} %, rcond < {})", run.index, pb.excluded_pixels,
                   pb.observed_pixels, percent, run.solver.rcond_threshold);
  }
}

// The solve's map error against a reference solve with M_BD to
// solver.reference_tolerance: the RMS over I, Q and U, μK (NaN without one).
double reference_error(const Problem& pb, const SolverSpec& sv, std::span<const double> b, std::span<const double> x,
                       int run_index) {
  if (!(sv.reference_tolerance > 0)) return std::nan("");
  const auto ref = pcg(*pb.a, *pb.bd, b, *pb.domain, {sv.reference_tolerance, 20 * sv.max_iterations});
  if (!ref.converged()) spdlog::warn("run {}: the reference solve did not reach {}", run_index, sv.reference_tolerance);
  const auto [ri, rqu] = rms_difference_uk(*pb.domain, x, ref.x);
  return pb.domain->n_stokes() == 3 ? std::sqrt((ri * ri + 2 * rqu * rqu) / 3) : ri;
}

}  // namespace

std::string detail_text(const std::string& fallback, const std::string& stop_detail) {
  std::string s = fallback;
  if (!stop_detail.empty()) s += (s.empty() ? "" : "; ") + stop_detail;
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s.empty() ? "-" : s;
}

std::string solve_label(const RunSpec& run, std::size_t k) {
  if (run.noise.realisations <= 1) return run.label;
  return run.label + " r=" + std::to_string(run.noise.realisation + static_cast<uint64_t>(k));
}

std::string map_png_tag(const std::string& hash, std::size_t k) { return hash + ".map" + std::to_string(k); }

std::size_t column_of(const char* name) {
  const auto& c = run_columns();
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

bool records_failure(const RunRecord& rec) {
  return !rec.solves.empty() && rec.solves.front().row[column_of("reason")] == "error";
}

namespace {

// What one solve's runs.tsv row is made of, gathered by solve_run.
struct SolveFacts {
  const RunSpec& run;
  const RunData& data;
  const Problem& pb;
  const PreconditionerSetup& pre;  // the preconditioner this solve used
  const SolveResult& res;
  int ranks;
  int k, n_rhs;  // this solve's realisation within the run, and how many
  bool imported, restart, posterior, two_level;
  std::string preconditioner, label;
  double err_i, err_qu, ref_err, solve_s, iter_s, kappa;
  // ms per A-product of de-pointing, FFTs, pointing and the reduction, then per M application.
  std::array<std::string, 5> per_call_ms;
};

// The runs.tsv row of one solve (run_columns' order), its memory columns
// left "-" for the caller (record_memory).
std::vector<std::string> solve_row(const SolveFacts& f) {
  const RunSpec& run = f.run;
  const SolverSpec& sv = run.solver;
  const PreconditionerSetup& pre = f.pre;
  const SolveResult& res = f.res;
  const double setup_s = f.data.operators_s + pre.setup_s;
  // An imported problem has no scan type, polariser or knee frequency: "-" (its scan column says input).
  std::vector<std::string> row = {
      "", f.imported ? "-" : case_of(run.scan.type), f.imported ? "input" : run.scan.type,
      f.imported ? "-" : sim::to_string(run.scan.polariser), f.preconditioner,
      f.two_level ? pre.coarse_space : "none", f.two_level ? sv.variant : "-",
      std::to_string(f.two_level ? pre.dim_z : 0), f.posterior || f.restart ? fmt_double(sv.eps_tol) : "-",
      std::to_string(sv.lambda_t), f.imported ? "-" : join_values(run.noise.fknee_list, 8),
      std::to_string(f.data.intervals), std::to_string(f.ranks), std::to_string(sv.threads),
      std::to_string(f.data.samples), std::to_string(f.pb.domain->n_global_pixels()),
      std::to_string(f.pb.excluded_pixels), std::to_string(run.noise.realisation + static_cast<uint64_t>(f.k)),
      std::to_string(res.iterations), res.converged() ? "true" : "false", to_string(res.reason),
      fmt_double(res.rel_residual.back()), fmt_double(res.true_rel_residual), fmt_double(f.err_i),
      fmt_double(f.err_qu), fmt_double(f.ref_err), fmt_seconds(f.data.sim_s), fmt_seconds(setup_s),
      fmt_seconds(pre.setup_s), fmt_double(pre.a_products), fmt_seconds(setup_s / f.n_rhs), fmt_seconds(f.solve_s),
      fmt_double(f.iter_s)};
  row.insert(row.end(), f.per_call_ms.begin(), f.per_call_ms.end());
  const std::vector<std::string> rest = {
      f.two_level ? join_values(pre.ritz_values, 8) : "-", f.two_level ? join_values(pre.ritz_residuals, 8) : "-",
      fmt_double(f.kappa), f.label, detail_text(pre.fallback, res.detail), fmt_seconds(pre.prior_s),
      fmt_seconds(pre.ritz_s), fmt_seconds(pre.az_s), fmt_seconds(pre.factor_s), fmt_seconds(pre.correction_s)};
  row.insert(row.end(), rest.begin(), rest.end());
  row.resize(column_of("coarse_storage"), "-");  // the memory columns between
  const auto coarse = coarse_cells(pre, res, f.two_level);
  row.insert(row.end(), coarse.begin(), coarse.end());
  const auto regime = regime_cells(run, f.imported);
  row.insert(row.end(), regime.begin(), regime.end());
  return row;
}

}  // namespace

// What a run solves from: its problem and right-hand sides, the input sky at
// this process's solved pixels (the map error's) and its I map (the map
// plots', process 0).
struct RunInputs {
  RunData data;
  std::vector<double> truth, input_i;  // (n_pixels × n_stokes) and (12 nside²), or empty
};

// The run's problem simulated (or read) on cx.comm, with the right-hand sides
// of the realisations `solved` (and the prior's with with_prior).
RunInputs prepare_inputs(const RunSpec& run, const RunContext& cx, bool with_prior, const std::vector<bool>& solved,
                         MemoryPhases& phases, std::optional<ImportCounts>& imported_counts) {
  const Communicator& comm = cx.comm;
  const bool writer = comm.rank() == 0;
  RunInputs in;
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
  // The simulation keeps the sky at its pixels: the full maps go as soon as
  // the signal is made, unless the next run of the sweep simulates from them
  // (the I map stays for the map plots).
  const auto sky_used = [&] {
    if (cx.draw_maps) in.input_i = run_sky.i;
    if (!next_run_shares_sky(cx.spec, run)) cx.skies.release();
  };
  in.data = prepare_run(run, run_sky, comm, with_prior, &phases, sky_used, holders, solved);
  const Problem& pb = in.data.pb;
  if (imported) {
    double runs = static_cast<double>(PixelRuns::count(pb.pointing->pixel_index()));
    comm.allreduce_sum(std::span<double>(&runs, 1));
    imported_counts = ImportCounts{pb.observed_pixels, pb.pointing->n_stokes() != 3 || pb.pointing->weights_in_table(),
                                   static_cast<std::size_t>(runs)};
    InputSkyAtPixels sky = read_input_sky(run.input, pb.domain->sky_pixels(), cx.draw_maps);
    in.truth = std::move(sky.at_pixels);
    in.input_i = std::move(sky.i);
  } else {
    in.truth = std::move(in.data.truth);
  }
  log_problem(run, pb, in.data.samples);
  return in;
}

// How one solve of a run went, as solve_run measured it.
struct SolveOutcome {
  const SolveResult& res;
  const Preconditioner& m;  // the preconditioner it used
  int k;                    // its realisation within the run
  bool bd_first;            // the M_BD solve that gives the series its Z_D
  double solve_s;
  // ms per A-product of de-pointing, FFTs, pointing and the reduction, then per M application.
  std::array<std::string, 5> per_call_ms;
};

// One solve's record: its spectrum study (the run's first solve, with
// output.spectrum_steps), its map written (output.maps), its map errors
// logged, its runs.tsv row and histories.
SolveRecord record_solve(const RunSpec& run, const RunContext& cx, const std::string& hash, const RunInputs& in,
                         const PreconditionerSetup& pre, const SolveOutcome& o) {
  const SolverSpec& sv = run.solver;
  const ExperimentSpec& spec = cx.spec;
  const RunData& data = in.data;
  const Problem& pb = data.pb;
  const SolveResult& res = o.res;
  const auto ks = static_cast<std::size_t>(o.k);
  const std::string label = solve_label(run, ks);
  const bool imported = run.input.enabled();
  const bool posterior = sv.a_posteriori(), restart = sv.harvests();
  const double ref_err = reference_error(pb, sv, data.bs[ks], res.x, run.index);
  SolveRecord out;
  // Figure 1: extreme Ritz values of M A for the preconditioner this solve used.
  double kappa = std::nan("");
  if (spec.output.spectrum_steps > 0 && o.k == 0) {
    TsvTable spectrum({"run", "which", "index", "value"});
    kappa = spectrum_study(pb, o.m, data.bs[0], spec.output.spectrum_steps, 0, spectrum);
    spdlog::info("run {}: condition number of M A about {:.3e} ({} Arnoldi steps)", run.index, kappa,
                 spec.output.spectrum_steps);
    for (const auto& row : spectrum.rows()) out.spectrum.push_back({row[1], row[2], row[3]});
    char kap[32];
    std::snprintf(kap, sizeof kap, "%.3g", kappa);
    out.kappa = kap;
  }
  if (spec.output.maps)
    out.map_digest = write_run_map(cx, run, pb, res.x, data.binned_bs[ks], journal_map_path(cx.dir, hash, ks),
                                   map_png_tag(hash, ks), in.input_i, label);
  const auto [err_i, err_qu] = rms_difference_uk(*pb.domain, res.x, in.truth);
  const double iter_s = res.iterations > 0 ? o.solve_s / (res.iterations + 1) : 0.0;  // +1: the final true residual
  spdlog::info("run {}: {} after {} iterations, residual {:.3e} (true {:.3e}), {:.2f} s, map error I {:.3f} uK",
               run.index, to_string(res.reason), res.iterations, res.rel_residual.back(), res.true_rel_residual,
               o.solve_s, err_i);
  if (!res.converged())
    spdlog::warn("run {} ({}) did not converge: {}: {}", run.index, label, to_string(res.reason), res.detail);
  else if (!res.detail.empty())
    spdlog::warn("run {} ({}): {}", run.index, label, res.detail);
  const bool two_level = !o.bd_first && pre.dim_z > 0;
  const SolveFacts facts{run, data, pb, pre, res, cx.comm.size(), o.k, run.noise.realisations, imported, restart,
                         posterior, two_level, restart && two_level ? std::string("two_level") : o.m.name(), label,
                         err_i, err_qu, ref_err, o.solve_s, iter_s, kappa, o.per_call_ms};
  out.row = solve_row(facts);
  for (double r : res.rel_residual) out.history.push_back(fmt_double(r));
  for (double d : res.invariant_drift) out.coarse_drift.push_back(fmt_double(d));
  return out;
}

RunRecord solve_run(const RunSpec& run, const RunContext& cx, const std::string& hash, MemoryPhases& phases,
                    std::optional<ImportCounts>& imported_counts, const RealisationShare& share) {
  const ExperimentSpec& spec = cx.spec;
  const Communicator& comm = cx.comm;
  const bool writer = comm.rank() == 0;
  const int n_runs = static_cast<int>(spec.runs.size());
  RunRecord rec;
  const SolverSpec& sv = run.solver;
  const bool posterior = sv.a_posteriori();
  const int n_rhs = run.noise.realisations;
  // Monte-Carlo with a_posteriori_cg: the first solve (M_BD) yields Z_D for
  // the others, unless solver.series_prior asks for a noise-only prior.
  const bool cg_from_first = sv.z_from_first_solve(n_rhs);
  const bool restart = sv.harvests();

  std::vector<bool> solved(static_cast<std::size_t>(n_rhs));
  for (int k = 0; k < n_rhs; ++k) solved[static_cast<std::size_t>(k)] = share.records(k) || (cg_from_first && k == 0);
  RunInputs in = prepare_inputs(run, cx, posterior && !cg_from_first, solved, phases, imported_counts);
  RunData& data = in.data;
  Problem& pb = data.pb;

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
    if (!solved[ks]) continue;  // another group's
    const bool bd_first = cg_from_first && k == 0;
    const std::string label = solve_label(run, ks);
    const auto t_solve = std::chrono::steady_clock::now();
    ProgressLine line(writer ? cx.options.progress : ProgressMode::off, run.index, n_runs, label, sv.tolerance,
                      sv.max_iterations);
    InterruptibleProgress progress(line, cx.options.check_interrupt);
    std::vector<double> x0;  // the deflated start: Zᵀ r₀ = 0 (docs/two_level.md)
    PcgOptions popt = solve_options(sv, pre, bd_first, data.bs[ks], x0);
    // solver.refine_solves: this two-level solve's directions refine Z_D for
    // the next (the series' first two-level solve is realisation 1 or 0).
    const int first_two_level = cg_from_first ? 1 : 0;
    const bool refines = sv.coarse_space == "a_posteriori_cg" && pre.two_level && k >= first_two_level &&
                         k < first_two_level + sv.refine_solves && k + 1 < n_rhs;
    popt.keep_directions = refines;
    // A restarted solve starts from M_BD each time (pre then only reports
    // the previous restart's harvest and holds no preconditioner).
    const Preconditioner& m = bd_first || restart ? static_cast<const Preconditioner&>(*pb.bd) : *pre.m;
    // The per-iteration breakdown (paper figure 10): A·x's parts and M's application.
    const TimedPreconditioner timed(m);
    pb.a->set_timing(true);
    const ProductTimings before = pb.a->timings();
    SolveResult res;
    if (restart) {
      RestartResult rr = deflated_restart_pcg(*pb.a, *pb.bd, data.bs[ks], stop, restart_options(sv), &progress);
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
    if (!share.records(k)) continue;  // solved for its Z_D only: group 0 records it
    const std::array<std::string, 5> per_call_ms{
        per_product_ms(after.depoint_s, before.depoint_s), per_product_ms(after.fft_s, before.fft_s),
        per_product_ms(after.point_s, before.point_s), per_product_ms(after.reduce_s, before.reduce_s),
        restart ? "nan" : fmt_double(1e3 * timed.seconds() / std::max(1, timed.applications()))};
    rec.solves.push_back(record_solve(run, cx, hash, in, pre, {res, m, k, bd_first, solve_s, per_call_ms}));
    if (refines) {  // after the row: it reports the space this solve used
      const std::size_t before_dim = pre.dim_z, directions = res.directions.size();
      pre = refine_preconditioner(pb, sv, pre, res);
      spdlog::info("run {}: coarse space refined on span(Z_D, the {} directions of solve {}): dimension {} → {}, "
                   "{:.2f} s, no A-product",
                   run.index, directions, k + 1, before_dim, pre.dim_z, pre.setup_s);
    }
  }
  phases.end_phase("solve");
  return rec;
}

}  // namespace mm::exp
