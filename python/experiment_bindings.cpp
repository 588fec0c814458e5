// simulate(), run() and interval_share(): experiments (a YAML file or a dict
// of the same tree) from Python, through the CLI's parser, simulation and runner.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

#include "experiments/modes/inputs_figure.hpp"
#include "experiments/modes/noise_filter_figure.hpp"
#include "experiments/modes/sizes_table.hpp"
#include "experiments/run/all_or_none.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/run/memory_guard.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/run_data.hpp"
#include "experiments/run/runner.hpp"
#include "experiments/run/sky_cache.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "experiments/spec/spec_error.hpp"
#include "experiments/spec/thread_count.hpp"
#include "python/bindings.hpp"
#include "python/mpi_comm.hpp"
#include "python/yaml_from_python.hpp"
#include "sim/scan.hpp"
#include "solver/pointing.hpp"

#ifndef MAPMAKER_SOURCE_ROOT
#define MAPMAKER_SOURCE_ROOT ""
#endif

namespace mm::py_api {

namespace py = pybind11;

namespace {

// spec: a path (str or os.PathLike) to a YAML file, or a dict of the same
// tree. overrides: "key.path=value" as --set. threads: auto resolved for this process.
exp::ExperimentSpec load_spec(const py::handle& spec, const std::vector<std::string>& overrides,
                              const Communicator& comm) {
  exp::ExperimentSpec out;
  if (py::isinstance<py::dict>(spec)) {
    YAML::Node root = yaml_from_python(spec, "");
    for (const auto& o : overrides) exp::apply_override(root, o, "<dict>");
    out = exp::parse_experiment(root, "<dict>", MAPMAKER_SOURCE_ROOT);
  } else {
    const auto path = py::str(py::module_::import("os").attr("fspath")(spec)).cast<std::string>();
    out = exp::load_experiment(path, overrides, MAPMAKER_SOURCE_ROOT);
  }
  exp::resolve_auto_threads(out, comm);
  return out;
}

template <class T>
py::array_t<T> array_of(std::span<const T> v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// This process's share of run `index`'s problem, in the export's layout.
py::dict simulate(const py::handle& spec_obj, int index, const std::vector<std::string>& overrides,
                  const py::object& comm_obj) {
  const auto comm = communicator_from(comm_obj);
  const exp::ExperimentSpec spec = load_spec(spec_obj, overrides, *comm);
  if (index < 1 || index > static_cast<int>(spec.runs.size()))
    throw py::value_error("run = " + std::to_string(index) + ": the experiment has runs 1 … " +
                          std::to_string(spec.runs.size()));
  const exp::RunSpec& run = spec.runs[static_cast<std::size_t>(index) - 1];
  if (run.input.enabled())
    throw exp::SpecError(spec.source_file, "input.dir",
                         "simulate() simulates; this experiment reads " + run.input.dir +
                             " (numpy.load its arrays, or mapmaker.solve_export)");
  std::optional<sim::Observation> obs;
  exp::SkyCache skies;
  std::size_t first_sample = 0;
  std::vector<std::vector<double>> rows;
  std::vector<double> qu;
  {
    py::gil_scoped_release release;
    const sim::SkyMaps& sky = skies.get(run.sky, run.scan.nside);
    obs = exp::simulate_observation(run, sky, *comm);
    first_sample = exp::share_first_sample(run.scan, comm->rank(), comm->size());
    rows = exp::inverse_noise_rows(*obs, run.solver);
    if (obs->n_stokes == 3) qu = Pointing::polariser_weights(obs->scan.psi_rad);
  }
  const std::size_t n = obs->scan.n_samples(), k = obs->scan.n_intervals();
  const auto ns = static_cast<std::size_t>(obs->n_stokes);
  const auto sn = static_cast<py::ssize_t>(n), sk = static_cast<py::ssize_t>(k);
  py::dict d;
  d["pixels"] = array_of<int64_t>(obs->scan.pixels, {sn});
  std::vector<double> w(n * ns, 1.0);  // (n × n_stokes): 1, cos 2ψ, sin 2ψ, as the export writes them
  for (std::size_t t = 0; ns == 3 && t < n; ++t) {
    w[3 * t + 1] = qu[2 * t];
    w[3 * t + 2] = qu[2 * t + 1];
  }
  d["weights"] = array_of<double>(w, {sn, static_cast<py::ssize_t>(ns)});
  d["psi"] = ns == 3 ? py::object(array_of<double>(obs->scan.psi_rad, {sn})) : py::none();
  d["tod"] = array_of<double>(obs->tod, {sn});
  std::vector<int64_t> iv(2 * k);  // (K × 2) [begin, end) in the whole scan's sample numbers
  for (std::size_t j = 0; j < k; ++j) {
    iv[2 * j] = static_cast<int64_t>(first_sample + obs->scan.interval_begin[j]);
    iv[2 * j + 1] = static_cast<int64_t>(first_sample + obs->scan.interval_begin[j + 1]);
  }
  d["intervals"] = array_of<int64_t>(iv, {sk, 2});
  std::vector<int64_t> detector(k);  // (K) the scan.detectors entry each interval is from
  for (std::size_t j = 0; j < k; ++j)
    detector[j] = static_cast<int64_t>(exp::detector_of_interval(run.scan, obs->scan.first_interval + j));
  d["detector"] = array_of<int64_t>(detector, {sk});
  const std::size_t width = static_cast<std::size_t>(run.solver.lambda_t) + 1;
  std::vector<double> padded(k * width, 0.0);  // (K × (λ_T + 1)), a short interval's row padded with zeros
  for (std::size_t j = 0; j < k; ++j)
    std::copy(rows[j].begin(), rows[j].end(), padded.begin() + static_cast<long>(j * width));
  d["ninv_rows"] = array_of<double>(padded, {sk, static_cast<py::ssize_t>(width)});
  std::vector<double> sigma2(k), fknee(k), alpha(k), fmin(k);
  for (std::size_t j = 0; j < k; ++j) {
    sigma2[j] = obs->noise[j].sigma2_k2;
    fknee[j] = obs->noise[j].fknee_hz;
    alpha[j] = obs->noise[j].alpha;
    fmin[j] = obs->noise[j].fmin_hz;
  }
  py::dict noise;
  noise["sigma2_k2"] = array_of<double>(sigma2, {sk});
  noise["fknee_hz"] = array_of<double>(fknee, {sk});
  noise["alpha"] = array_of<double>(alpha, {sk});
  noise["fmin_hz"] = array_of<double>(fmin, {sk});
  noise["sample_rate_hz"] = run.scan.sample_rate_hz;
  d["noise"] = noise;
  if (run.sky.enabled) {
    const sim::SkyMaps& sky = skies.get(run.sky, run.scan.nside);
    const std::size_t npix = sky.i.size();
    // (n_stokes × n_pix) I [Q U], healpy's layout and Result.map's (the
    // export's sky.npy is its transpose).
    std::vector<double> x(sky.i);
    if (ns == 3) {
      x.insert(x.end(), sky.q.begin(), sky.q.end());
      x.insert(x.end(), sky.u.begin(), sky.u.end());
    }
    d["sky"] = array_of<double>(x, {static_cast<py::ssize_t>(ns), static_cast<py::ssize_t>(npix)});
  } else {
    d["sky"] = py::none();
  }
  d["nside"] = run.scan.nside;
  d["stokes"] = ns == 3 ? "IQU" : "I";
  d["lambda_t"] = run.solver.lambda_t;
  d["sample_rate_hz"] = run.scan.sample_rate_hz;
  d["first_sample"] = first_sample;
  d["first_interval"] = obs->scan.first_interval;
  d["label"] = run.label;
  return d;
}

// The experiment run as `mapmaker run` runs it; the paths it wrote.
py::dict run(const py::handle& spec_obj, const std::string& out, const std::vector<std::string>& overrides,
             const py::object& comm_obj, bool resume, bool retry_failed, bool force, double memory_limit_gib,
             bool progress) {
  const auto comm = communicator_from(comm_obj);
  const exp::ExperimentSpec spec = load_spec(spec_obj, overrides, *comm);
  if (!force && spec.mode == "solve")  // as the CLI's guard: every process checks, all agree
    exp::all_or_none(*comm, [&] {
      if (const auto limit = exp::memory_limit(memory_limit_gib)) exp::check_memory(spec, *limit);
    });
  py::dict d;
  const std::string dir = out.empty() ? "results/" + spec.name : out;
  if (spec.mode != "solve") {  // counting and drawing need no second process
    std::vector<std::string> files;
    if (comm->rank() == 0) {
      py::gil_scoped_release release;
      std::filesystem::create_directories(dir);
      if (spec.mode == "sizes")
        files.push_back(exp::write_sizes_table(spec, dir));
      else
        for (const auto& f :
             spec.mode == "inputs" ? exp::write_inputs_figure(spec, dir) : exp::write_noise_filter_figure(spec, dir))
          files.push_back((std::filesystem::path(dir) / f).string());
    }
    d["dir"] = dir;
    d["files"] = files;
    return d;
  }
  exp::RunnerOptions opt;
  opt.out_dir = out;
  opt.resume = resume;
  opt.retry_failed = retry_failed;
  opt.progress = progress ? exp::ProgressMode::log : exp::ProgressMode::off;
  opt.comm = comm.get();
  // Ctrl-C: Python's handler only flags it, so the sweep asks after every
  // iteration and between runs. On one process only: a process that stopped
  // alone would leave the others in a reduction.
  if (comm->size() == 1)
    opt.check_interrupt = [] {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw exp::Interrupted("interrupted");
    };
  exp::ExperimentOutputs o;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    try {
      o = exp::run_experiment(spec, opt);
    } catch (const exp::Interrupted&) {
      interrupted = true;  // the KeyboardInterrupt stays set, raised below with the GIL held
    }
  }
  if (interrupted) throw py::error_already_set();
  d["dir"] = o.dir;
  d["runs_tsv"] = o.runs_tsv;
  d["history_tsv"] = o.history_tsv;
  d["spec_yaml"] = o.spec_yaml;
  d["convergence_png"] = o.convergence_png;
  d["map_fits"] = o.map_fits;
  d["map_pngs"] = o.map_pngs;
  d["not_converged"] = o.not_converged;
  d["failed"] = o.failed;
  d["resumed_runs"] = o.resumed_runs;
  return d;
}

}  // namespace

void bind_experiments(py::module_& m) {
  m.def("simulate", &simulate, py::arg("spec"), py::kw_only(), py::arg("run") = 1,
        py::arg("overrides") = std::vector<std::string>{}, py::arg("comm") = py::none(),
        R"(Simulates run `run` (1-based) of an experiment (a YAML path or a dict of the same tree)
and returns this process's share of the problem it solves, in the export's
layout (docs/data_format.md): a dict with pixels, weights, psi, tod, intervals
(in the whole scan's sample numbers), ninv_rows, noise (the PSD parameters per
interval), sky (or None), nside, stokes, lambda_t, sample_rate_hz,
first_sample, first_interval, label. overrides: "key.path=value" as --set.)");
  m.def("run", &run, py::arg("spec"), py::kw_only(), py::arg("out") = "",
        py::arg("overrides") = std::vector<std::string>{}, py::arg("comm") = py::none(), py::arg("resume") = false,
        py::arg("retry_failed") = false, py::arg("force") = false, py::arg("memory_limit_gib") = 0.0,
        py::arg("progress") = false,
        R"(Runs an experiment as `mapmaker run` does (same tables, plots and journal under out,
default results/NAME) and returns the paths written: a dict with dir, runs_tsv,
history_tsv, spec_yaml, convergence_png, map_fits, map_pngs, not_converged,
failed, resumed_runs.)");
  m.def(
      "interval_share",
      [](const py::array_t<int64_t, py::array::c_style | py::array::forcecast>& intervals, int size, int rank) {
        if (intervals.ndim() != 2 || intervals.shape(1) != 2)
          throw py::value_error("intervals: expected shape [n_intervals, 2]");
        if (size < 1 || rank < 0 || rank >= size)
          throw py::value_error("rank " + std::to_string(rank) + " of " + std::to_string(size) + ": out of range");
        std::vector<std::size_t> begin{0};
        for (py::ssize_t j = 0; j < intervals.shape(0); ++j)
          begin.push_back(static_cast<std::size_t>(intervals.at(j, 1) - intervals.at(0, 0)));
        const auto parts = sim::split_intervals(begin, size);
        return py::make_tuple(parts[static_cast<std::size_t>(rank)], parts[static_cast<std::size_t>(rank) + 1]);
      },
      py::arg("intervals"), py::arg("size"), py::arg("rank"),
      R"(The intervals [first, last) process `rank` of `size` holds when the CLI shares
them out (balanced by samples): pass those rows to solve(..., comm=...) to get the CLI's results.)");
  m.def(
      "set_log_level",
      [](const std::string& level) {
        const auto l = spdlog::level::from_str(level);
        if (l == spdlog::level::off && level != "off")
          throw py::value_error("log level: expected trace | debug | info | warn | error | off, got " + level);
        spdlog::set_level(l);
      },
      py::arg("level"), "The library's log level on stderr, as the CLI's --log-level (default info).");
}

}  // namespace mm::py_api
