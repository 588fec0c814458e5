#include "report/regime_points.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "report/residual_levels.hpp"
#include "report/runs.hpp"

namespace mm::report {
namespace {

// The label's swept keys before its solver part: "scan.sample_rate_hz=10
// noise.fknee_hz=0.25 solver={…}" gives {scan.sample_rate_hz: 10, …}. Only
// scalar values are read; the solver mapping is what differs within a point.
std::string point_key(const std::string& label) {
  const std::size_t at = label.rfind("solver=", 0) == 0 ? 0 : label.find(" solver=");
  return at == std::string::npos ? label : label.substr(0, at);
}

std::map<std::string, std::string> swept_values(const std::string& key) {
  std::map<std::string, std::string> out;
  std::istringstream in(key);
  std::string token;
  while (in >> token) {
    const std::size_t eq = token.find('=');
    if (eq != std::string::npos) out[token.substr(0, eq)] = token.substr(eq + 1);
  }
  return out;
}

// A scan key of the point: the swept value, else the spec's, else fallback
// (NaN: the study must give it).
double scan_value(const std::map<std::string, std::string>& swept, const YAML::Node& spec, const std::string& key,
                  double fallback, const std::string& spec_path) {
  const auto it = swept.find("scan." + key);
  if (it != swept.end()) return std::stod(it->second);
  if (spec["scan"] && spec["scan"][key]) return spec["scan"][key].as<double>();
  if (std::isnan(fallback))
    throw std::runtime_error(spec_path + ": a regime study must give scan." + key + " (in the file or its sweep)");
  return fallback;
}

}  // namespace

std::string coarse_space_title(const std::string& coarse_space) {
  if (coarse_space == "a_priori") return "a priori";
  if (coarse_space == "a_posteriori") return "a posteriori (Arnoldi)";
  if (coarse_space == "a_posteriori_cg") return "a posteriori (first PCG)";
  return coarse_space;
}

RegimeStudy read_regime_study(const std::string& dir) {
  namespace fs = std::filesystem;
  RegimeStudy study;
  study.dir = dir;
  const std::string spec_path = dir + "/spec.yaml";
  if (!fs::exists(spec_path)) throw std::runtime_error(spec_path + ": not found (the study has not been run)");
  const YAML::Node spec = YAML::LoadFile(spec_path);
  study.name = spec["name"] ? spec["name"].as<std::string>() : fs::path(dir).filename().string();
  const std::vector<Run> runs = read_runs(dir + "/runs.tsv");
  const auto histories = read_histories(dir + "/history.tsv");
  const double nan = std::nan("");

  // Points in the order of their first run; within a point, one run per coarse space.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Run*>> by_point;
  for (const Run& r : runs) {
    const std::string key = point_key(r.label) + "|" + r.polariser;
    if (!by_point.count(key)) order.push_back(key);
    by_point[key].push_back(&r);
  }
  for (const std::string& key : order) {
    const auto& members = by_point[key];
    const Run* bd = nullptr;
    for (const Run* r : members)
      if (r->preconditioner == "bd") bd = r;
    if (!bd) continue;  // a point without M_BD has nothing to be compared with
    const auto swept = swept_values(point_key(bd->label));
    study.scan = bd->scan;
    const double nside = scan_value(swept, spec, "nside", 256, spec_path);
    study.nside = static_cast<int>(nside);
    study.pixel_deg = std::sqrt(4 * M_PI / (12 * nside * nside)) * 180 / M_PI;
    RegimePoint p;
    p.polariser = bd->polariser;
    p.rate_hz = scan_value(swept, spec, "sample_rate_hz", 50, spec_path);
    p.speed_deg_s = scan_value(swept, spec, "scan_speed_deg_s", bd->scan == "grid" ? 1.0 : nan, spec_path);
    p.fknee_hz = bd->fknee_hz;
    p.samples = bd->samples;
    p.samples_per_crossing = study.pixel_deg * p.rate_hz / p.speed_deg_s;
    p.knee_pixels = p.speed_deg_s / (p.fknee_hz * study.pixel_deg);
    p.knee_samples = p.rate_hz / p.fknee_hz;
    p.bd_iterations = bd->iterations;
    p.bd_converged = bd->converged;
    const auto bd_history = histories.find(bd->run);
    for (const Run* r : members) {
      if (r->preconditioner != "two_level") continue;
      const auto h = histories.find(r->run);
      if (bd_history == histories.end() || h == histories.end())
        throw std::runtime_error(dir + "/history.tsv: no history for run " + std::to_string(r->run) + " or its M_BD run");
      Outcome o;
      o.coarse_space = r->coarse_space;
      o.dim_z = r->dim_z;
      const LevelGain g = gain_at_common_level(bd_history->second, h->second);
      o.level = g.level;
      if (o.level > 0) {
        o.bd_iterations = g.bd_its;
        o.iterations = g.other_its;
        o.iteration_gain = g.factor;
        o.bd_time_s = bd->setup_s + bd->iter_s * o.bd_iterations;
        o.time_s = r->setup_s + r->iter_s * o.iterations;
        o.time_gain = o.bd_time_s / o.time_s;
        const double saved = bd->iter_s * o.bd_iterations - r->iter_s * o.iterations;
        o.break_even_solves = saved > 0 ? std::max(0.0, r->setup_s - bd->setup_s) / saved : HUGE_VAL;
      } else {
        o.iteration_gain = o.time_gain = o.break_even_solves = nan;  // neither reached 1e-3: nothing to compare
      }
      p.outcomes[o.coarse_space] = o;
    }
    study.points.push_back(p);
  }
  if (study.points.empty()) throw std::runtime_error(dir + "/runs.tsv: no point with an M_BD run");
  return study;
}

}  // namespace mm::report
