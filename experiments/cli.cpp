#include "experiments/cli.hpp"

#include <healpix_cxx/error_handling.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "experiments/io/folder_lock.hpp"
#include "experiments/io/output_staging.hpp"
#include "experiments/io/problem_export.hpp"
#include "experiments/modes/inputs_figure.hpp"
#include "experiments/modes/noise_filter_figure.hpp"
#include "experiments/modes/noise_fit_table.hpp"
#include "experiments/modes/sizes_table.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/run/memory_guard.hpp"
#include "experiments/run/runner.hpp"
#include "experiments/run/scan_coverage.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"
#include "experiments/spec/spec_hash.hpp"
#include "experiments/spec/thread_count.hpp"

#ifndef MAPMAKER_VERSION
#define MAPMAKER_VERSION "unknown"
#endif
#ifndef MAPMAKER_SOURCE_ROOT
#define MAPMAKER_SOURCE_ROOT ""
#endif

namespace mm::exp {

namespace {

const char* kMainHelp = R"(mapmaker: CMB map-making with two-level preconditioners

usage: mapmaker [--log-level LEVEL] <command> [options]
       mapmaker --version | --help

commands:
  run FILE.yaml     simulate and solve every run of an experiment, write tables and plots
  check FILE.yaml   validate an experiment, list its runs and their memory; run nothing
  export FILE.yaml --out DIR
                    write each run's simulated problem as .npy arrays + manifest.yaml
  fit-noise DIR --out FILE.tsv
                    fit a noise model (sigma2, f_knee, alpha) to each interval of an export

global options:
  --log-level LEVEL  trace | debug | info | warn | error | off (default info)
  --version          print the version and exit
  --help, -h         this text; `mapmaker <command> --help` for a command

exit status: 0 success, 1 failure while running (or a run too large for the memory),
2 bad usage or bad experiment file, 3 `run --strict` with a solve that did not converge,
4 `run` where a run failed and the others completed (its row says reason error).
Experiment keys are documented in docs/experiments.md.
)";

const char* kRunHelp = R"(usage: mapmaker run FILE.yaml [--out DIR] [--set key.path=value]... [--resume]
                    [--retry-failed] [--reuse DIR]... [--strict] [--memory-limit GiB] [--force]

Simulates and solves every point of the experiment's sweep and writes, under
results/NAME/ (or DIR): runs.tsv (one row per solve), history.tsv (residual per
iteration), spec.yaml (the description as run) and convergence.png, and
journal/ (one entry per completed run, for --resume).

options:
  --out DIR               write results to DIR instead of results/NAME
  --set key.path=value    override one key (repeatable), typed and checked like the
                          file, e.g. --set noise.fknee_hz=0.5 --set 'sweep.solver.lambda_t=[1024,8192]'
  --resume                skip the runs whose spec (spec_hash) already has a complete
                          journal entry in the output folder: an interrupted sweep goes on
  --retry-failed          with --resume: solve again the runs whose entry records a failure
                          (without it a recorded failure is taken from the journal as is)
  --reuse DIR             take the runs that DIR's journal holds completed with the very same
                          spec (spec_hash and its text) instead of solving them, copying
                          their entries into this folder's journal (repeatable; after the
                          folder's own journal with --resume). E.g. a weak scaling study's
                          N-process run that is the strong study's: --reuse results/strong/npN
  --strict                exit 3, after writing the tables, if any solve did not converge
                          (reason max_iterations, breakdown or stagnation)

A run that fails (an error while simulating or solving it; under mpirun, bad
data in any process's share, which every process meets alike) is recorded as
its outcome, a row with reason "error" and the message in its detail column,
and the sweep goes on; the exit status is then 4, after the tables are written.
  --memory-limit GiB      refuse a run estimated to need more than this (default: the
                          machine's MemAvailable)
  --force                 run even if a run's memory estimate exceeds the limit
  --help, -h              this text

Progress (run k of n, iteration, residual, elapsed and estimated time left) is
shown on one line when stderr is a terminal, and logged at most every 30 s
otherwise (a redirected log, a batch job).
Under `mpirun -np N` the stationary intervals are shared out over the N
processes (results do not depend on N); process 0 writes the outputs.
With `input: {dir: DIR}` in the experiment, the problem is read from an
export (`mapmaker export`) instead of simulated; each process reads only
its intervals' samples.
)";

const char* kExportHelp = R"(usage: mapmaker export FILE.yaml --out DIR [--set key.path=value]...

Simulates each run of the experiment and writes its problem, solving nothing:
pixels.npy (HEALPix RING index per sample, int64), weights.npy (n_samples x 3
for I Q U: 1, cos 2psi, sin 2psi; x 1 for I), tod.npy (K_CMB), intervals.npy
(K x 2 [begin, end)), ninv_rows.npy (K x (lambda_t + 1), the N^-1 first rows the
solver uses), sky.npy (the input sky at scan.nside, when sky.enabled) and
manifest.yaml (nside, stokes, lambda_t, units, seed, each array's dtype and
shape, the experiment). One run goes to DIR; a sweep of n runs to DIR/run1 ...
DIR/run<n>. An experiment reads it back with `input: {dir: DIR}`. Format:
docs/data_format.md. Runs on one process; noise.realisations must be 1.

options:
  --out DIR               the directory to write (required)
  --set key.path=value    override one key (repeatable), as for `mapmaker run`
  --help, -h              this text
)";

const char* kCheckHelp = R"(usage: mapmaker check FILE.yaml [--set key.path=value]... [--memory-limit GiB] [--force]

Validates the experiment (every key, type, range and file), prints the expanded
list of runs with their sizes, the observed pixels and those the solve will
exclude (from the scan alone, by the solver's rcond rule; a few seconds per 10⁷
samples, shared by runs with the same scan and noise; above 1e9 samples, or 1e8
in one interval, "not counted" and said why), and an estimate of their peak
memory, and runs nothing. Warns when a run would exclude more than 0.5 %.
Exits 2 naming the bad key if the description is invalid, 1 if a run's memory
estimate exceeds the limit (as `mapmaker run` would refuse it).

options:
  --set key.path=value    override one key (repeatable), as for `mapmaker run`
  --memory-limit GiB      the limit for the memory check (default: MemAvailable)
  --force                 no memory check
  --help, -h              this text
)";

const char* kFitNoiseHelp = R"(usage: mapmaker fit-noise DIR --out FILE.tsv [--map MAP.fits] [--fmax-hz F]

Fits P(f) = sigma2 t_samp (f^alpha + f_knee^alpha) / f^alpha to each stationary
interval of the export in DIR (Whittle likelihood on the tapered periodogram of
the first differences, with Fisher errors) and writes one row per interval:
interval, begin, end, sigma2_k2, sigma2_k2_err, fknee_hz, fknee_hz_err, alpha,
alpha_err, filled_samples, converged. An experiment builds N^-1 from it with
`input: {dir: DIR, noise_fit: FILE.tsv}` (at its solver.lambda_t), in place of
the export's ninv_rows.npy. Runs on one process. See docs/experiments.md,
"Noise from the data".

options:
  --out FILE.tsv   the table to write (required)
  --map MAP.fits   fit the residual d - P m against this HEALPix map (I, or I Q U
                   as run<k>_map.fits holds it) instead of the TOD: where the sky
                   is bright its signal would add to the periodogram. Flagged
                   samples (pixel -1), with or without a map, and samples of a
                   pixel the map does not hold are filled by linear
                   interpolation and left out of the white level
  --fmax-hz F      highest frequency fitted, Hz (default: Nyquist)
  --help, -h       this text
)";

struct Parsed {
  std::string file, out;
  std::vector<std::string> sets;
  bool help = false;
  bool resume = false, strict = false, retry_failed = false;  // run only
  std::vector<std::string> reuse;  // run only: --reuse folders, in order
  bool force = false;                   // no memory check
  double memory_limit_gib = 0;          // 0: the machine's available memory
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An option's value that must be a finite number > 0; `expected` says what,
// e.g. "a positive number of GiB, e.g. --memory-limit 2.5".
double parse_positive(const std::string& opt, const std::string& v, const std::string& expected) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(x > 0) || !std::isfinite(x)) throw UsageError(opt + " = " + v + ": expected " + expected);
  return x;
}

double parse_gib(const std::string& opt, const std::string& v) {
  return parse_positive(opt, v, "a positive number of GiB, e.g. --memory-limit 2.5");
}

// --out's folder: refused when empty, which would quietly mean results/NAME.
std::string non_empty_out(const std::string& dir) {
  if (dir.empty()) throw UsageError("--out needs a folder, got an empty one (leave --out out for results/NAME)");
  // Refused here, where every process sees the same: later, the first to
  // create the folder fails alone and the others are aborted (MPI_ABORT).
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::path p = fs::path(dir); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        throw UsageError("--out " + dir + ": " + (p == fs::path(dir) ? std::string("is") : p.string() + " is") +
                         " a file, not a folder");
      break;
    }
    if (p == p.parent_path()) break;
  }
  return dir;
}

// A --reuse folder: one that `mapmaker run` wrote, i.e. with a journal/.
std::string result_folder(const std::string& opt, const std::string& dir) {
  if (!std::filesystem::is_directory(std::filesystem::path(dir) / "journal"))
    throw UsageError(opt + " " + dir + ": not a result folder of mapmaker run (it has no journal/)");
  return dir;
}

// Which options a command takes beyond --set, --force and --memory-limit:
// an option another command has is refused by name, not silently ignored
// (issue 31: export took --resume, --strict and --reuse and did nothing).
enum class Takes { check, run, export_ };

// A value option given twice is refused: which one wins would be a guess.
void set_once(std::string& slot, const std::string& opt, const std::string& v) {
  if (!slot.empty()) throw UsageError(opt + " given twice (" + slot + " and " + v + "): give it once");
  slot = v;
}

Parsed parse_command_args(const std::vector<std::string>& a, std::size_t i, Takes takes) {
  Parsed p;
  const char* command = takes == Takes::run ? "run" : takes == Takes::check ? "check" : "export";
  const bool out_ok = takes != Takes::check, run_ok = takes == Takes::run;
  bool memory_limit_seen = false;
  for (; i < a.size(); ++i) {
    const std::string& s = a[i];
    auto value = [&](const std::string& opt) -> std::string {
      if (i + 1 >= a.size()) throw UsageError(opt + " needs a value");
      return a[++i];
    };
    auto not_here = [&](const std::string& opt) {
      return UsageError(std::string(command) + " does not take " + opt +
                        (opt == "--out" ? " (check writes nothing)" : " (an option of mapmaker run)"));
    };
    const std::string name = s.substr(0, s.find('='));
    if ((name == "--out" && !out_ok) ||
        (!run_ok && (name == "--resume" || name == "--strict" || name == "--retry-failed" || name == "--reuse")))
      throw not_here(name);
    if (s == "--help" || s == "-h") p.help = true;
    else if (s == "--set") p.sets.push_back(value(s));
    else if (s.rfind("--set=", 0) == 0) p.sets.push_back(s.substr(6));
    else if (s == "--out") set_once(p.out, s, non_empty_out(value(s)));
    else if (s.rfind("--out=", 0) == 0) set_once(p.out, "--out", non_empty_out(s.substr(6)));
    else if (s == "--resume") p.resume = true;
    else if (s == "--strict") p.strict = true;
    else if (s == "--retry-failed") p.retry_failed = true;
    else if (s == "--reuse") p.reuse.push_back(result_folder(s, value(s)));
    else if (s == "--force") p.force = true;
    else if (name == "--memory-limit") {
      if (memory_limit_seen) throw UsageError("--memory-limit given twice: give it once");
      memory_limit_seen = true;
      p.memory_limit_gib = parse_gib(name, s == name ? value(s) : s.substr(name.size() + 1));
    } else if (!s.empty() && s[0] == '-') throw UsageError("unknown option " + s);
    else if (p.file.empty()) p.file = s;
    else throw UsageError("unexpected argument " + s + " (one experiment file per call)");
  }
  if (!p.help && p.file.empty()) throw UsageError("missing the experiment file (FILE.yaml)");
  return p;
}

// Refuses (ResourceError) an experiment with a run that would not fit, before
// anything is allocated. Every process checks its own machine; one reduction
// makes them agree, so none goes on alone into a collective.
void guard_memory(const ExperimentSpec& spec, const Parsed& p, const Communicator& comm) {
  if (p.force || spec.mode != "solve") return;  // sizes, inputs and noise_filter allocate no TOD
  const auto limit = memory_limit(p.memory_limit_gib);
  if (!limit) {
    spdlog::warn("cannot tell the available memory (no /proc/meminfo, no sysconf): no memory check");
    return;
  }
  std::string message;
  double refused = 0;
  try {
    check_memory(spec, *limit);
  } catch (const ResourceError& e) {
    message = e.what();
    refused = 1;
  }
  comm.allreduce_sum(std::span<double>(&refused, 1));
  if (refused > 0)
    throw ResourceError(message.empty() ? std::string("a run needs more memory than another process has") : message);
}

// The experiment, with solver.threads: auto resolved for this process.
ExperimentSpec load_for_this_process(const Parsed& p, const Communicator& comm) {
  ExperimentSpec spec = load_experiment(p.file, p.sets, MAPMAKER_SOURCE_ROOT);
  resolve_auto_threads(spec, comm);
  return spec;
}

// The part of a run's description that decides which pixels it excludes:
// runs that differ only in other keys share one coverage count.
std::string coverage_key(const RunSpec& r, const OutputSpec& output) {
  std::string key;
  std::istringstream lines(canonical_run_text(r, output));
  for (std::string line; std::getline(lines, line);)
    for (const char* prefix : {"scan.", "noise.fknee_hz=", "noise.sigma2_k2=", "solver.lambda_t=", "solver.apodize=",
                               "solver.rcond_threshold="})
      if (line.rfind(prefix, 0) == 0) key += line + "\n";
  return key;
}

// check's table: the runs, their sizes, the pixels each will exclude and the
// memory estimates (process 0).
void print_check_table(const Parsed& p, const ExperimentSpec& spec) {
  std::printf("%s: valid, %zu run%s\n", p.file.c_str(), spec.runs.size(), spec.runs.size() == 1 ? "" : "s");
  std::printf("%-4s  %-13s  %-9s  %12s  %9s  %17s  %10s  %s\n", "run", "scan", "polariser", "samples", "pixels",
              "excluded", "peak mem", "label");
  double worst = 0;
  std::map<std::string, ScanCoverage> coverages;
  std::vector<std::string> warnings, notes;
  for (const auto& r : spec.runs) {
    const bool imported = r.input.enabled();
    // An import's pixels and weight pairs counted from its arrays: its estimate is then that of its data.
    std::optional<ImportCounts> counts;
    if (imported) counts = count_import(r.input);
    const auto m = estimate_memory(r, spec.output, 1, counts ? &*counts : nullptr);
    worst = std::max(worst, m.peak_bytes);
    std::string pixels = std::to_string(m.size.pixels_estimate) + (imported ? "" : "~"), excluded = "-";
    if (!imported && spec.mode == "solve") {
      const std::string key = coverage_key(r, spec.output);
      auto it = coverages.find(key);
      if (it == coverages.end()) it = coverages.emplace(key, scan_coverage(r)).first;
      const ScanCoverage& c = it->second;
      if (!c.counted) {
        excluded = "not counted";
        notes.push_back("run " + std::to_string(r.index) + ": pixels estimated, exclusions not counted: " + c.why_not +
                        "; the run counts its own");
      } else {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%zu (%.2f %%)", c.excluded, c.excluded_percent());
        pixels = std::to_string(c.observed);
        excluded = buf;
      }
      if (c.counted && c.excluded_percent() > kExcludedWarnPercent)
        warnings.push_back("run " + std::to_string(r.index) + ": " +
                           excluded_pixels_warning(c.excluded, c.observed, r.solver.rcond_threshold));
    }
    std::printf("%-4d  %-13s  %-9s  %12zu  %9s  %17s  %10s  %s\n", r.index, imported ? "input" : r.scan.type.c_str(),
                imported ? "-" : sim::to_string(r.scan.polariser).c_str(), m.size.samples, pixels.c_str(),
                excluded.c_str(), human_bytes(m.peak_bytes).c_str(), r.label.c_str());
  }
  if (spec.mode != "solve")  // sizes, inputs and noise_filter allocate no TOD: the column is what a solve would need
    std::printf("mode %s: nothing is solved; a solve of the largest run would need about %s\n", spec.mode.c_str(),
                human_bytes(worst).c_str());
  else
    std::printf("runs execute one after another: peak memory about %s\n", human_bytes(worst).c_str());
  for (const auto& n : notes) std::printf("%s\n", n.c_str());
  std::fflush(stdout);  // the table before a refusal's message on stderr
  for (const auto& w : warnings) spdlog::warn("{}", w);
}

int cmd_check(const Parsed& p, const Communicator& comm) {
  const ExperimentSpec spec = load_for_this_process(p, comm);
  if (comm.rank() == 0) print_check_table(p, spec);
  // Every process, after the table: the guard's reduction is collective (a
  // process that returned before it would leave the others waiting forever).
  guard_memory(spec, p, comm);
  return 0;
}

int cmd_export(const Parsed& p, const Communicator& comm) {
  if (p.out.empty()) throw UsageError("export needs --out DIR");
  const ExperimentSpec spec = load_for_this_process(p, comm);
  // Simulating the whole scan on one process is what an export is: writing
  // shares from several would need one file written by many.
  if (comm.size() > 1)
    throw UsageError("export runs on one process, not under mpirun -np " + std::to_string(comm.size()));
  for (const auto& e : export_problems(spec, p.out))
    std::printf("wrote: %s (%s)\n", (std::filesystem::path(e.dir) / "manifest.yaml").string().c_str(),
                human_bytes(e.bytes).c_str());
  return 0;
}

int cmd_fit_noise(const std::vector<std::string>& a, std::size_t i, const Communicator& comm) {
  NoiseFitRequest r;
  for (; i < a.size(); ++i) {
    const std::string& s = a[i];
    auto value = [&](const std::string& opt) -> std::string {
      if (i + 1 >= a.size()) throw UsageError(opt + " needs a value");
      return a[++i];
    };
    if (s == "--help" || s == "-h") {
      if (comm.rank() == 0) std::fputs(kFitNoiseHelp, stdout);
      return 0;
    }
    if (s == "--out") set_once(r.out, s, value(s));
    else if (s == "--map") set_once(r.map, s, value(s));
    else if (s == "--fmax-hz") r.fmax_hz = parse_positive(s, value(s), "a positive number of Hz");
    else if (!s.empty() && s[0] == '-') throw UsageError("unknown option " + s);
    else if (r.dir.empty()) r.dir = s;
    else throw UsageError("unexpected argument " + s + " (one export folder per call)");
  }
  if (r.dir.empty()) throw UsageError("fit-noise needs the export's folder (DIR, holding manifest.yaml)");
  if (r.out.empty()) throw UsageError("fit-noise needs --out FILE.tsv");
  if (std::filesystem::is_directory(r.out)) throw UsageError("--out " + r.out + ": is a folder, not a file");
  if (comm.size() > 1)
    throw UsageError("fit-noise runs on one process, not under mpirun -np " + std::to_string(comm.size()));
  if (!std::filesystem::is_directory(r.dir)) throw UsageError(r.dir + ": not a folder (an export's, holding manifest.yaml)");
  const std::size_t n = write_noise_fit(r);
  std::printf("wrote: %s (%zu interval%s)\n", r.out.c_str(), n, n == 1 ? "" : "s");
  return 0;
}

int cmd_run(const Parsed& p, const Communicator& comm) {
  const ExperimentSpec spec = load_for_this_process(p, comm);
  guard_memory(spec, p, comm);
  RunnerOptions opt;
  opt.out_dir = p.out;
  opt.resume = p.resume;
  opt.retry_failed = p.retry_failed;
  opt.reuse_dirs = p.reuse;
  opt.progress = ::isatty(STDERR_FILENO) != 0 ? ProgressMode::terminal : ProgressMode::log;
  opt.comm = &comm;
  if (spec.mode != "solve") {
    if (comm.rank() != 0) return 0;  // counting and drawing need no second process
    const std::string dir = p.out.empty() ? "results/" + spec.name : p.out;
    // As a solve's result: one writer, the new files staged beside the folder
    // and swapped in together; the folder's other files are kept.
    const FolderLock lock = FolderLock::acquire(dir, "run");
    StagedFolder staged = StagedFolder::begin(dir);
    const std::string stage = staged.path();
    std::vector<std::string> written;
    if (spec.mode == "sizes") {
      written.push_back(std::filesystem::path(write_sizes_table(spec, stage)).filename().string());
    } else {
      written = spec.mode == "inputs" ? write_inputs_figure(spec, stage) : write_noise_filter_figure(spec, stage);
    }
    staged.carry_over([&](const std::string& name) { return !std::filesystem::exists(std::filesystem::path(stage) / name); });
    staged.publish();
    for (const auto& f : written)
      std::printf("%s: %s/%s\n", spec.mode == "sizes" ? "table" : "wrote", dir.c_str(), f.c_str());
    return 0;
  }
  const auto out = run_experiment(spec, opt);
  if (comm.rank() != 0) return 0;
  std::printf("table: %s\nhistory: %s\n", out.runs_tsv.c_str(), out.history_tsv.c_str());
  if (!out.convergence_png.empty()) std::printf("plot: %s\n", out.convergence_png.c_str());
  for (const auto& f : out.map_fits) std::printf("map: %s\n", f.c_str());
  for (const auto& f : out.map_pngs) std::printf("map plot: %s\n", f.c_str());
  if (!out.failed.empty()) {  // the tables are written: fail only now
    std::fflush(stdout);
    std::fprintf(stderr, "mapmaker: %zu run%s failed (reason error in runs.tsv):\n", out.failed.size(),
                 out.failed.size() == 1 ? "" : "s");
    for (const auto& w : out.failed) std::fprintf(stderr, "  %s\n", w.c_str());
    return 4;
  }
  if (p.strict && !out.not_converged.empty()) {  // the tables are written: fail only now
    std::fflush(stdout);
    std::fprintf(stderr, "mapmaker: --strict: %zu solve%s did not converge:\n", out.not_converged.size(),
                 out.not_converged.size() == 1 ? "" : "s");
    for (const auto& w : out.not_converged) std::fprintf(stderr, "  %s\n", w.c_str());
    return 3;
  }
  return 0;
}

// A failure while running, possibly on this process alone: its message, then
// every process is ended. Alone there is no other process to stop: return, and
// Open MPI prints no MPI_ABORT banner after the message.
int fail_running(const Communicator& comm, const std::string& what) {
  if (comm.size() > 1) std::fprintf(stderr, "mapmaker: error on process %d: %s\n", comm.rank(), what.c_str());
  else std::fprintf(stderr, "mapmaker: error: %s\n", what.c_str());
  std::fflush(stderr);
  if (comm.size() > 1) comm.abort(1);
  return 1;
}

}  // namespace

int cli_main(const std::vector<std::string>& args, const Communicator& comm) {
  auto logger = spdlog::stderr_color_mt("mapmaker");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  const bool first = comm.rank() == 0;  // what every process would say, said once
  std::string cmd;                       // the command, for messages that would not name it
  try {
    std::size_t i = 0;
    for (; i < args.size(); ++i) {
      const std::string& s = args[i];
      if (s == "--version") {
        if (first) std::printf("mapmaker %s\n", MAPMAKER_VERSION);
        return 0;
      }
      if (s == "--help" || s == "-h") {
        if (first) std::fputs(kMainHelp, stdout);
        return 0;
      }
      if (s == "--log-level" || s.rfind("--log-level=", 0) == 0) {
        std::string level;
        if (s == "--log-level") {
          if (i + 1 >= args.size()) throw UsageError("--log-level needs a value");
          level = args[++i];
        } else {
          level = s.substr(12);
        }
        const auto l = spdlog::level::from_str(level);
        if (l == spdlog::level::off && level != "off")
          throw UsageError("--log-level: expected trace | debug | info | warn | error | off, got " + level);
        spdlog::set_level(l);
        continue;
      }
      break;
    }
    if (!first) spdlog::set_level(spdlog::level::off);
    if (i >= args.size()) throw UsageError("missing a command (run, check, export or fit-noise)");
    cmd = args[i];
    if (cmd == "run") {
      const Parsed p = parse_command_args(args, i + 1, Takes::run);
      if (p.help) return first ? std::fputs(kRunHelp, stdout), 0 : 0;
      return cmd_run(p, comm);
    }
    if (cmd == "check") {
      const Parsed p = parse_command_args(args, i + 1, Takes::check);
      if (p.help) return first ? std::fputs(kCheckHelp, stdout), 0 : 0;
      return cmd_check(p, comm);
    }
    if (cmd == "export") {
      const Parsed p = parse_command_args(args, i + 1, Takes::export_);
      if (p.help) return first ? std::fputs(kExportHelp, stdout), 0 : 0;
      return cmd_export(p, comm);
    }
    if (cmd == "fit-noise") return cmd_fit_noise(args, i + 1, comm);
    if (cmd == "help") return first ? std::fputs(kMainHelp, stdout), 0 : 0;
    throw UsageError("unknown command " + cmd + " (expected run, check, export or fit-noise)");
  } catch (const UsageError& e) {  // every process sees the same arguments
    if (first) std::fprintf(stderr, "mapmaker: %s\nTry 'mapmaker --help'.\n", e.what());
    return 2;
  } catch (const ResourceError& e) {  // the processes agreed (guard_memory)
    if (first) std::fprintf(stderr, "mapmaker: error: %s\n", e.what());
    return 1;
  } catch (const CollectiveFailure& e) {  // every process threw it alike (all_fail_alike): said once, no abort
    if (first) std::fprintf(stderr, "mapmaker: error: %s\n", e.what());
    return 1;
  } catch (const SpecError& e) {  // every process reads the same file
    if (first) std::fprintf(stderr, "mapmaker: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {  // "std::bad_alloc" alone names no cause
    return fail_running(comm, "out of memory in `" + cmd + "`: an allocation failed, the experiment (or its data) is "
                                  "larger than this machine's memory" +
                                  (cmd == "check" ? std::string(" can describe (check generates each stationary "
                                                                "interval's pointing to count its pixels)")
                                                  : std::string("; `mapmaker check` estimates each run's peak")));
  } catch (const std::exception& e) {  // possibly this process alone: end them all
    return fail_running(comm, e.what());
  } catch (const PlanckError& e) {  // HEALPix's own, not a std::exception
    return fail_running(comm, std::string("HEALPix: ") + e.what());
  }
}

}  // namespace mm::exp
