#include "bench/memory_rows.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mm::bench {

namespace {

namespace fs = std::filesystem;
constexpr double kMiB = 1024.0 * 1024.0;

// What one child run reports: the first row of its runs.tsv.
struct RunPeak {
  double peak_bytes = 0;
  double private_bytes = 0;  // the peak less the shared libraries' pages (peak_private_mib)
  double samples = 0;
  double pixels = 0;
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("memory bench: cannot write " + path.string());
}

// Runs a shell command, its output to `log`; throws naming the log if it fails.
void run_logged(const std::string& command, const fs::path& log) {
  const std::string line = command + " > " + quoted(log.string()) + " 2>&1";
  if (std::system(line.c_str()) != 0)
    throw std::runtime_error("memory bench: `" + command + "` failed (see " + log.string() + ")");
}

RunPeak read_run_peak(const fs::path& runs_tsv) {
  std::ifstream in(runs_tsv);
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row))
    throw std::runtime_error("memory bench: " + runs_tsv.string() + " has no run");
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::istringstream ls(s);
    for (std::string c; std::getline(ls, c, '\t');) cells.push_back(c);
    return cells;
  };
  const auto names = split(header), cells = split(row);
  auto number = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i)
      if (names[i] == name) return std::stod(cells[i]);
    throw std::runtime_error("memory bench: " + runs_tsv.string() + " has no column " + name);
  };
  return {number("peak_rss_mib") * kMiB, number("peak_private_mib") * kMiB, number("samples"), number("pixels")};
}

// The YAML of case 1 (the quickstart's scan, sky and noise) at one thread.
std::string case1_yaml(bool quick) {
  if (!quick) return "name: memory_case1\nseed: 1\nsolver: {threads: 1}\n";
  return "name: memory_case1\nseed: 1\nscan: {nside: 64, grid: {lines: 32, passes: 2}}\nsky: {nside: 64}\n"
         "solver: {threads: 1, lambda_t: 512}\n";
}

// Big circles at case 1's size per 8 circles: one stationary interval a circle,
// so that they share out over processes.
std::string circles_yaml(int circles, bool quick) {
  const int revolutions = quick ? 4 : 16, spr = quick ? 2048 : 8192;
  return "name: memory_circles\nseed: 1\nscan: {type: big_circles, nside: " + std::string(quick ? "64" : "256") +
         ", circles: {count: " + std::to_string(circles) + ", revolutions: " + std::to_string(revolutions) +
         ", samples_per_revolution: " + std::to_string(spr) + "}}\n" + (quick ? "sky: {nside: 64}\n" : "") +
         "solver: {threads: 1" + (quick ? ", lambda_t: 512" : "") + "}\n";
}

class ChildRuns {
 public:
  explicit ChildRuns(const MemoryBenchSettings& s) : s_(s), dir_(s.work_dir) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // `mapmaker export` of the experiment `yaml` into dir_/name.
  fs::path exported(const std::string& name, const std::string& yaml) {
    const fs::path spec = dir_ / (name + ".yaml"), out = dir_ / name;
    write_text(spec, yaml);
    run_logged(quoted(s_.mapmaker) + " export " + quoted(spec.string()) + " --out " + quoted(out.string()),
               dir_ / (name + ".export.log"));
    return out;
  }

  // The peak of solving the experiment `yaml` on `processes` processes.
  RunPeak solved(const std::string& name, const std::string& yaml, int processes) {
    const fs::path spec = dir_ / (name + ".yaml"), out = dir_ / (name + ".out");
    write_text(spec, yaml);
    std::string command = quoted(s_.mapmaker) + " run " + quoted(spec.string()) + " --out " + quoted(out.string());
    if (processes > 1)
      command = quoted(s_.mpiexec) + " --oversubscribe -np " + std::to_string(processes) + " " + command;
    spdlog::info("memory: {} on {} process{}", name, processes, processes > 1 ? "es" : "");
    run_logged(command, dir_ / (name + ".log"));
    return read_run_peak(out / "runs.tsv");
  }

  // max_iterations: 0 for the solver's default. A run's peak is set before
  // its iterations (reading, assembling: docs/performance.md), so a capped
  // solve peaks as the whole one does, in less time.
  RunPeak solved_import(const std::string& name, const fs::path& export_dir, int processes, int max_iterations = 0) {
    std::string solver = "solver: {threads: 1";
    if (max_iterations > 0) solver += ", max_iterations: " + std::to_string(max_iterations);
    return solved(name, "name: " + name + "\ninput: {dir: " + export_dir.string() + "}\n" + solver + "}\n", processes);
  }

 private:
  const MemoryBenchSettings& s_;
  fs::path dir_;
};

std::string mib(double bytes) {
  std::ostringstream o;
  o.precision(3);
  o << bytes / kMiB << " MiB";
  return o.str();
}

}  // namespace

std::vector<Row> memory_rows(const MemoryBenchSettings& s) {
  // Open MPI refuses root without these (this project's machines run as root).
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  ChildRuns runs(s);
  std::vector<Row> rows;
  auto per_sample = [](const RunPeak& r) { return r.peak_bytes / r.samples; };
  // PCG's x, r, z, p, q, b and M_BD's blocks and inverse, per I Q U pixel (memory_estimate.cpp).
  auto pixel_domain = [](const RunPeak& r) { return r.pixels * (6 * 3 + 2 * 6 + 1) * 8.0; };

  const std::string case1 = case1_yaml(s.quick);
  const RunPeak imported = runs.solved_import("case1_import", runs.exported("case1", case1), 1);
  rows.push_back({"peak RSS: imported case 1", "1 process, " + mib(imported.peak_bytes), 1,
                  static_cast<std::size_t>(imported.samples), per_sample(imported),
                  "16 B/sample + pixel domain + 32 MiB",
                  (16 * imported.samples + pixel_domain(imported) + 32 * kMiB) / imported.samples});

  const RunPeak simulated = runs.solved("case1_simulated", case1, 1);
  const double sky_nside = s.quick ? 64 : 512;
  const double sky_maps = 3 * 12 * sky_nside * sky_nside * 8;
  rows.push_back({"peak RSS: simulated case 1", "1 process, " + mib(simulated.peak_bytes), 1,
                  static_cast<std::size_t>(simulated.samples), per_sample(simulated),
                  "24 B/sample + input sky maps + 32 MiB",
                  (24 * simulated.samples + sky_maps + 32 * kMiB) / simulated.samples});

  // A multi-interval import at three sizes (1.0e6 to 8.4e6 samples), on one
  // process and on two: the fixed part of each process weighs less as the
  // data grow, and the ratio of the two falls with them.
  std::vector<RunPeak> one;
  for (const int circles : {8, 32, 64}) {
    const std::string tag = "circles" + std::to_string(circles);
    const fs::path data = runs.exported(tag, circles_yaml(circles, s.quick));
    const RunPeak p1 = runs.solved_import(tag + "_np1", data, 1, 30);
    one.push_back(p1);
    const auto n = static_cast<std::size_t>(p1.samples);
    rows.push_back({"peak RSS: imported circles",
                    std::to_string(circles) + " intervals, 1 process, " + mib(p1.peak_bytes), 1, n, per_sample(p1), "", 0});
    if (s.mpiexec.empty()) continue;
    const RunPeak p2 = runs.solved_import(tag + "_np2", data, 2, 30);
    Row r{"peak RSS: imported circles", std::to_string(circles) + " intervals, 2 processes, each " + mib(p2.peak_bytes),
          1, n, p2.peak_bytes / p2.samples, "0.6 x the 1-process peak", 0.6 * per_sample(p1)};
    r.processes = 2;
    rows.push_back(r);
    // The same without the pages two processes on a node share (binary, libraries).
    rows.push_back({"peak private: imported circles",
                    std::to_string(circles) + " intervals, 1 process, " + mib(p1.private_bytes), 1, n,
                    p1.private_bytes / p1.samples, "", 0});
    Row q{"peak private: imported circles",
          std::to_string(circles) + " intervals, 2 processes, each " + mib(p2.private_bytes), 1, n,
          p2.private_bytes / p2.samples, "0.6 x the 1-process private peak", 0.6 * p1.private_bytes / p1.samples};
    q.processes = 2;
    rows.push_back(q);
  }
  // peak = fixed + slope · samples, through the smallest and the largest.
  const RunPeak& small = one.front();
  const RunPeak& big = one.back();
  const auto slope_of = [&](double RunPeak::*bytes) {
    return (big.*bytes - small.*bytes) / (big.samples - small.samples);
  };
  const auto fixed_of = [&](double RunPeak::*bytes) { return small.*bytes - slope_of(bytes) * small.samples; };
  const auto at = static_cast<std::size_t>(big.samples);
  rows.push_back({"peak RSS slope", "imported circles, 1 process, bytes per sample", 1, at,
                  slope_of(&RunPeak::peak_bytes), "", 0});
  rows.push_back({"peak RSS fixed part", "imported circles, 1 process, MiB (not per sample)", 1, at,
                  fixed_of(&RunPeak::peak_bytes) / kMiB, "", 0});
  rows.push_back({"peak private fixed part", "imported circles, 1 process, MiB (not per sample)", 1, at,
                  fixed_of(&RunPeak::private_bytes) / kMiB, "", 0});
  return rows;
}

}  // namespace mm::bench
