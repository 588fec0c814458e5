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
#include "experiments/io/folder_lock.hpp"
#include "experiments/io/output_files.hpp"
#include "experiments/io/output_staging.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/build_commit.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/run/memory_guard.hpp"
#include "experiments/run/memory_phases.hpp"
#include "experiments/run/peak_memory.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/progress.hpp"
#include "experiments/run/run_journal.hpp"
#include "experiments/run/series_parts.hpp"
#include "experiments/run/sky_cache.hpp"
#include "experiments/run/solve_run.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"
#include "experiments/spec/spec_hash.hpp"
#include "plots/gnuplot.hpp"
#include "solver/ritz.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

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

// Every process reaches this point before any goes on.
void world_barrier(const Communicator& comm) {
  double token = 0;
  comm.allreduce_sum(std::span<double>(&token, 1));
}

// Solves one run on cx.comm and records its outcome, a failure included,
// with its memory (largest process) and identity.
RunRecord solve_and_record(const RunSpec& run, const RunContext& cx, const std::string& hash, const std::string& text,
                           const RealisationShare& share) {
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
    rec = solve_run(run, cx, hash, phases, imported_counts, share);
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

}  // namespace

const std::vector<std::string>& run_table_columns() {
  static const std::vector<std::string> c = [] {
    auto v = run_columns();
    v.push_back("spec_hash");
    return v;
  }();
  return c;
}

ExperimentOutputs run_experiment(const ExperimentSpec& spec, const RunnerOptions& options) {
  ExperimentOutputs out;
  const SerialCommunicator serial;
  const Communicator& comm = options.comm ? *options.comm : serial;
  const bool writer = comm.rank() == 0;  // every process computes, process 0 writes
  out.dir = options.out_dir.empty() ? (fs::path("results") / spec.name).string() : options.out_dir;
  // One writer per folder (folder_lock.hpp): process 0 writes, so it holds
  // the lock; the others learn of any refusal (another writer, a lock that is
  // a symbolic link) with its message, and all stop alike.
  std::optional<FolderLock> lock;
  all_fail_alike(comm, [&] {
    if (!writer) return;
    lock.emplace(FolderLock::acquire(out.dir, "run"));
    // The journal is written into and cleaned: through a symbolic link that
    // would be a folder outside --out, the user's (issue 31).
    const fs::path journal = fs::path(out.dir) / "journal";
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(journal, ec);
    if (fs::is_symlink(st) || (fs::exists(st) && !fs::is_directory(st)))
      throw OutputError(journal.string() + (fs::is_symlink(st) ? " is a symbolic link" : " is not a folder") +
                        ": the journal must be a folder of the result's own; remove it");
  });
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
  // mpi.groups: the processes split into groups, each on its own
  // communicator. The realisations of a Monte-Carlo series are shared out
  // over the groups (realisation_groups); the other runs are dealt to them in
  // turn. Each group's process 0 writes the journal entries (or its part of
  // a series') and maps of what it solved, and process 0 of all builds the
  // tables from the journal once every group is done.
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
  const RunContext world_cx{spec, options, comm, out.dir, skies, draw_maps};  // for a series all groups share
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
  // Per run: how many groups share its realisations, and for a run dealt
  // whole, the group it goes to.
  std::vector<int> sharing(spec.runs.size()), dealt_to(spec.runs.size(), 0);
  int dealt = 0;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const RunSpec& run = spec.runs[i];
    sharing[i] = realisation_groups(run, groups);
    if (sharing[i] == 1) dealt_to[i] = dealt++ % groups;
    if (sharing[i] == 1 && dealt_to[i] != my_group) continue;
    if (options.check_interrupt) options.check_interrupt();
    const std::string text = canonical_run_text(run, spec.output);
    const std::string hash = spec_hash(run, spec.output);
    std::optional<RunRecord>& rec = records[i];
    // A shared series is looked up by process 0 of all, for every group alike.
    if (options.resume || !options.reuse_dirs.empty()) rec = resumable(run, sharing[i] > 1 ? world_cx : cx, hash, text);
    if (!rec && sharing[i] > 1 && my_group >= sharing[i]) continue;  // fewer realisations than groups: none here
    if (rec) {
      if (group_writer && records_failure(*rec))
        spdlog::warn("run {}/{}: {}: its recorded failure is taken from journal/{}.tsv (--retry-failed solves it "
                     "again)", run.index, n_runs, run.label, hash);
      else
        spdlog::info("run {}/{}: {}: resumed from journal/{}.tsv, skipped", run.index, n_runs, run.label, hash);
      // Only the process that read the journal holds the entry's rows.
      if (const std::string then = group_writer && !rec->solves.empty() ? rec->solves.front().row[column_of("threads")] : "-";
          then != "-" && then != std::to_string(run.solver.threads))
        spdlog::info("run {}: its entry was solved with {} thread{}, this process has {}: taken as is (the threads "
                     "change the map's sums in the last bits only)", run.index, then, then == "1" ? "" : "s",
                     run.solver.threads);
      ++out.resumed_runs;
    } else if (sharing[i] > 1) {
      RunRecord part = solve_and_record(run, cx, hash, text, {my_group, sharing[i]});
      part.spec_hash = part_hash(hash, my_group, sharing[i]);
      if (group_writer) write_journal_entry(out.dir, part);  // process 0 puts the parts together (merge_parts)
    } else {
      rec = solve_and_record(run, cx, hash, text, {});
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
      if (!records[i] && sharing[i] > 1) {
        spdlog::info("run {}/{}: {}: its {} realisations solved by groups 0 to {} of {}", run.index, n_runs, run.label,
                     run.noise.realisations, sharing[i] - 1, groups);
        records[i] = merge_parts(out.dir, run, hash, text, sharing[i]);
      } else if (!records[i]) {
        spdlog::info("run {}/{}: {}: solved by group {} of {}", run.index, n_runs, run.label, dealt_to[i], groups);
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
  // Failed runs were logged as they failed; the CLI lists them once more at
  // the end, and Python returns them: not a third time here.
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
