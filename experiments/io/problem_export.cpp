#include "experiments/io/problem_export.hpp"

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <set>

#include "experiments/io/fault_injection.hpp"
#include "experiments/io/folder_lock.hpp"
#include "experiments/io/npy_file.hpp"
#include "experiments/io/output_files.hpp"
#include "experiments/io/output_staging.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/run/problem.hpp"
#include "experiments/run/run_data.hpp"
#include "experiments/run/sky_cache.hpp"
#include "experiments/spec/spec_error.hpp"
#include "solver/clock.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

struct Written {
  std::string name, file, dtype;
  std::vector<std::size_t> shape;
};

template <class T>
Written write_array(const fs::path& dir, const std::string& name, std::span<const T> values,
                    std::vector<std::size_t> shape, double& bytes) {
  const std::string file = name + ".npy";
  const std::string path = (dir / file).string();
  if (const int injected = fault_point("write", path); injected != 0) fail_output("write", path, injected);
  errno = 0;
  try {
    write_npy(path, values, shape);
  } catch (const NpyError& e) {  // a full disk, no permission: the OS reason with the path
    if (errno != 0) fail_output("write", path, errno);
    throw OutputError(e.what());
  }
  bytes += static_cast<double>(fs::file_size(dir / file));
  std::string dtype = std::is_same_v<T, double> ? "<f8" : std::is_same_v<T, int64_t> ? "<i8" : "<i4";
  return {name, file, dtype, std::move(shape)};
}

std::string manifest_text(const RunSpec& run, const ExperimentSpec& spec, int n_stokes,
                          const std::vector<Written>& arrays) {
  YAML::Emitter e;
  e << YAML::Comment("A map-making problem exported by mapmaker (docs/data_format.md)");
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "mapmaker-problem";
  e << YAML::Key << "format_version" << YAML::Value << 1;
  e << YAML::Key << "nside" << YAML::Value << run.scan.nside;
  e << YAML::Key << "ordering" << YAML::Value << "RING";
  e << YAML::Key << "stokes" << YAML::Value << (n_stokes == 3 ? "IQU" : "I");
  e << YAML::Key << "sample_rate_hz" << YAML::Value << run.scan.sample_rate_hz;
  e << YAML::Key << "lambda_t" << YAML::Value << run.solver.lambda_t;
  e << YAML::Key << "units" << YAML::Value << "K_CMB";
  e << YAML::Key << "seed" << YAML::Value << run.seed;
  e << YAML::Key << "noise_realisation" << YAML::Value << run.noise.realisation;
  e << YAML::Key << "arrays" << YAML::Value << YAML::BeginMap;
  for (const auto& a : arrays) {
    e << YAML::Key << a.name << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "file" << YAML::Value << a.file;
    e << YAML::Key << "dtype" << YAML::Value << a.dtype;
    e << YAML::Key << "shape" << YAML::Value << YAML::Flow << a.shape;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "source" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "file" << YAML::Value << spec.source_file;
  e << YAML::Key << "run" << YAML::Value << run.index;
  e << YAML::Key << "label" << YAML::Value << run.label;
  e << YAML::EndMap;
  e << YAML::Key << "spec" << YAML::Value << YAML::Load(spec.resolved_yaml);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

ExportedProblem export_run(const RunSpec& run, const ExperimentSpec& spec, SkyCache& skies, const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  if (const int injected = fault_point("mkdir", dir.string()); injected != 0)
    fail_output("create the folder", dir.string(), injected);
  fs::create_directories(dir);
  const SerialCommunicator serial;
  const sim::SkyMaps& sky = skies.get(run.sky, run.scan.nside);
  const sim::Observation obs = simulate_observation(run, sky, serial);
  // The same time domain, and the same checks, as a solve of this run.
  const TimeDomain td = simulated_time_domain(obs, run.solver, 0);
  validate_intervals(td.interval_begin, td.ninv_rows, td.lambda_t, td.origin);
  validate_pixels(td.pixels, td.nside, td.interval_begin, td.origin);
  validate_samples(td.tod, td.qu_weights, td.interval_begin, td.origin);
  validate_angles(td.psi_rad, td.interval_begin, td.origin);

  const std::size_t n = obs.scan.n_samples(), k = obs.scan.n_intervals();
  const auto ns = static_cast<std::size_t>(obs.n_stokes);
  ExportedProblem out{dir.string(), 0, 0};
  std::vector<Written> arrays;
  arrays.push_back(write_array<int64_t>(dir, "pixels", obs.scan.pixels, {n}, out.bytes));
  {
    // (n × n_stokes): 1, cos 2ψ, sin 2ψ, by the formula the solve's P uses,
    // so that an import is bit for bit the simulated problem.
    std::vector<double> w(n * ns, 1.0);
    if (ns == 3) {
      const std::vector<double> qu = Pointing::polariser_weights(td.psi_rad);
      for (std::size_t t = 0; t < n; ++t) {
        w[3 * t + 1] = qu[2 * t];
        w[3 * t + 2] = qu[2 * t + 1];
      }
    }
    arrays.push_back(write_array<double>(dir, "weights", w, {n, ns}, out.bytes));
  }
  arrays.push_back(write_array<double>(dir, "tod", obs.tod, {n}, out.bytes));
  {
    std::vector<int64_t> iv(2 * k);  // (K × 2) [begin, end)
    for (std::size_t j = 0; j < k; ++j) {
      iv[2 * j] = static_cast<int64_t>(obs.scan.interval_begin[j]);
      iv[2 * j + 1] = static_cast<int64_t>(obs.scan.interval_begin[j + 1]);
    }
    arrays.push_back(write_array<int64_t>(dir, "intervals", iv, {k, 2}, out.bytes));
  }
  {
    // (K × (λ_T + 1)); an interval shorter than λ_T + 1 has the band n − 1
    // (inverse_noise.hpp): its row is padded with zeros, which the import drops.
    const std::size_t width = static_cast<std::size_t>(run.solver.lambda_t) + 1;
    std::vector<double> rows(k * width, 0.0);
    for (std::size_t j = 0; j < k; ++j)
      std::copy(td.ninv_rows[j].begin(), td.ninv_rows[j].end(), rows.begin() + static_cast<long>(j * width));
    arrays.push_back(write_array<double>(dir, "ninv_rows", rows, {k, width}, out.bytes));
  }
  if (run.sky.enabled) {
    const std::size_t n_pix = sky.i.size();
    std::vector<double> x(n_pix * ns);  // (n_pix × n_stokes) I [Q U]
    for (std::size_t p = 0; p < n_pix; ++p) {
      x[p * ns] = sky.i[p];
      if (ns == 3) {
        x[p * 3 + 1] = sky.q[p];
        x[p * 3 + 2] = sky.u[p];
      }
    }
    arrays.push_back(write_array<double>(dir, "sky", x, {n_pix, ns}, out.bytes));
  }
  // Last: a directory with a manifest is complete.
  write_file_atomically((dir / "manifest.yaml").string(), manifest_text(run, spec, obs.n_stokes, arrays));
  out.seconds = seconds_since(t0);
  return out;
}

// The entries of an export folder that an earlier export wrote, and so are
// replaced by the new one: its manifest, the arrays that manifest names, and
// run<k> folders that hold nothing else themselves. Anything else (the
// .lock, a hand-placed backup.npy, a README in run7/) is the user's.
std::set<std::string> earlier_export_entries(const fs::path& dir) {
  std::set<std::string> own;
  const fs::path manifest = dir / "manifest.yaml";
  std::error_code ec;
  if (fs::is_regular_file(manifest, ec)) {
    try {
      const YAML::Node m = YAML::LoadFile(manifest.string());
      if (m.IsMap() && m["format"] && m["format"].as<std::string>("") == "mapmaker-problem") {
        own.insert("manifest.yaml");
        if (m["arrays"] && m["arrays"].IsMap())
          for (const auto& kv : m["arrays"])
            if (kv.second.IsMap() && kv.second["file"]) own.insert(kv.second["file"].as<std::string>(""));
      }
    } catch (const YAML::Exception&) {  // not an export's manifest: the user's file
    }
  }
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::size_t i = 3;
    if (name.compare(0, 3, "run") != 0 || !it->is_directory(ec)) continue;
    while (i < name.size() && name[i] >= '0' && name[i] <= '9') ++i;
    if (i == 3 || i != name.size()) continue;
    const auto inner = earlier_export_entries(it->path());
    bool only_export = inner.count("manifest.yaml") > 0;
    for (fs::directory_iterator jt(it->path(), ec), jend; only_export && !ec && jt != jend; jt.increment(ec))
      only_export = inner.count(jt->path().filename().string()) > 0;
    if (only_export) own.insert(name);
  }
  return own;
}

// The entries of dir that are neither an earlier export's nor the lock.
std::vector<std::string> foreign_entries(const fs::path& dir, const std::set<std::string>& own) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name != ".lock" && !own.count(name) && name.rfind(".staging.", 0) != 0) out.push_back(name);
  }
  return out;
}

}  // namespace

std::vector<ExportedProblem> export_problems(const ExperimentSpec& spec, const std::string& out_dir) {
  for (const auto& run : spec.runs) {
    if (run.input.enabled())
      throw SpecError(spec.source_file, "input.dir", "export writes a simulated problem; this experiment reads " +
                                                        run.input.dir + " (copy that directory instead)");
    if (run.noise.realisations != 1)
      throw SpecError(spec.source_file, "noise.realisations",
                      "export writes one TOD per run: must be 1 (choose it with noise.realisation), got " +
                          std::to_string(run.noise.realisations));
  }
  const FolderLock lock = FolderLock::acquire(out_dir, "export");  // one writer per folder
  // The whole export is staged beside the folder and swapped in at the end
  // (output_staging.hpp): until then the folder holds the previous export.
  StagedFolder staged = StagedFolder::begin(out_dir);
  SkyCache skies;
  std::vector<ExportedProblem> out;
  const bool one = spec.runs.size() == 1;
  for (const auto& run : spec.runs) {
    spdlog::info("run {}/{}: exporting {}", run.index, spec.runs.size(), run.label);
    const std::string sub = one ? "" : "run" + std::to_string(run.index);
    try {
      out.push_back(export_run(run, spec, skies, sub.empty() ? fs::path(staged.path()) : fs::path(staged.path()) / sub));
    } catch (const OutputError& e) {
      // Named by the file the user asked for, not the hidden staging folder
      // (/abs/.DIR.staging.PID/tod.npy), which is removed on the way out.
      std::string what = e.what();
      if (const auto at = what.find(staged.path()); at != std::string::npos)
        what.replace(at, staged.path().size(), out_dir);
      throw OutputError(what + " (" + out_dir + " keeps its previous contents)");
    }
    out.back().dir = (sub.empty() ? fs::path(out_dir) : fs::path(out_dir) / sub).string();
    spdlog::info("run {}: {} of arrays in {:.2f} s", run.index, human_bytes(out.back().bytes), out.back().seconds);
  }
  // The user's files stay; one that the new export would overwrite stops it,
  // the previous export left whole.
  const std::set<std::string> own = earlier_export_entries(out_dir);
  std::string clash;
  for (const auto& name : foreign_entries(out_dir, own))
    if (fs::exists(fs::path(staged.path()) / name)) clash += (clash.empty() ? "" : ", ") + name;
  if (!clash.empty())
    throw SpecError(out_dir, "", "holds " + clash + ", with files that no earlier export wrote, and this export "
                                 "would replace it: move those files, or export into another folder");
  staged.carry_over([own](const std::string& name) { return !own.count(name); });
  staged.publish();
  return out;
}

}  // namespace mm::exp
