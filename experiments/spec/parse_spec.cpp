#include "experiments/spec/parse_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include "experiments/io/input_file.hpp"
#include "experiments/io/problem_import.hpp"
#include "experiments/modes/noise_fit_table.hpp"
#include "experiments/spec/sweep_axes.hpp"
#include "experiments/spec/yaml_section.hpp"
#include "experiments/spec/yaml_tree.hpp"
#include "sim/cmb_sky.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

// The largest experiment file read (real ones are a few kilobytes).
constexpr std::uintmax_t kMaxExperimentBytes = 16'000'000;
// The most samples one run's scan may have (80 TB of TOD; the paper's
// largest case has 2e9).
constexpr double kMaxSamples = 1e13;

// A number as a user would write it (std::to_string prints 1.000000).
std::string fmt_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Sets root[a][b]… = value, creating maps on the way.
void set_path(YAML::Node& root, const std::string& path, const YAML::Node& value, const std::string& file) {
  const auto parts = split_path(path);
  if (parts.empty() || path.front() == '.' || path.back() == '.')
    throw SpecError(file, path, "not a key path (expected e.g. noise.fknee_hz)");
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    if (parts[i].empty()) throw SpecError(file, path, "empty key in key path");
    YAML::Node next = cur[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap())
      throw SpecError(file, path, "'" + parts[i] + "' is not a section");
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    chain.push_back(next);
  }
  // A mapping is merged into an existing section, key by key, so that sweeping
  // solver: [{preconditioner: bd}, …] keeps the file's other solver keys and
  // the other swept ones. Values are cloned: a sweep's nodes are shared by
  // all its points and must not be edited through one of them.
  YAML::Node target = chain.back()[parts.back()];
  if (value.IsMap() && target.IsDefined() && target.IsMap()) {
    for (const auto& kv : value) set_path(root, path + "." + kv.first.as<std::string>(), kv.second, file);
    return;
  }
  chain.back()[parts.back()] = YAML::Clone(value);
}

std::string resolve_file(YamlSection& s, const std::string& key, const std::string& value,
                         const std::string& data_root) {
  std::string found;
  if (fs::exists(value)) {
    found = value;
  } else if (fs::path(value).is_relative() && !data_root.empty() && fs::exists(fs::path(data_root) / value)) {
    found = (fs::path(data_root) / value).string();
  } else {
    s.fail(key, "file not found: " + value);
  }
  if (!fs::is_regular_file(found)) s.fail(key, "not a regular file: " + found);
  if (fs::file_size(found) == 0) s.fail(key, "empty file: " + found);
  return found;
}

// The C_ℓ table read as the sky will read it, so that a table of comments, a
// binary file or one shorter than lmax is refused by `check` (exit 2), not by
// the run. Read once per file and lmax: a sweep parses each run's sky.
void check_cl_table(YamlSection& s, const std::string& path, int lmax) {
  static std::mutex mutex;  // Python threads may load experiments at once
  static std::set<std::pair<std::string, int>> good;
  const std::lock_guard<std::mutex> lock(mutex);
  if (good.count({path, lmax})) return;
  try {
    sim::read_camb_spectra(path, lmax);
  } catch (const std::exception& e) {
    bool short_table = false;  // a good table that stops below lmax: sky.lmax is the key to change
    try {
      sim::read_camb_spectra(path, 2);
      short_table = true;
    } catch (const std::exception&) {
    }
    if (short_table) s.fail("lmax", std::string("beyond the C_ℓ table: ") + e.what());
    s.fail("cl_file", std::string("not a usable C_ℓ table: ") + e.what());
  }
  good.insert({path, lmax});
}

// scan.flags: the simulated glitches and cuts (sim/sample_flags.hpp).
sim::FlagParams parse_flags(YamlSection s) {
  sim::FlagParams f;
  auto fraction = [&](const char* key, double fallback) {
    const double v = s.non_negative(key, fallback);
    if (v >= 1) s.fail(key, "must be < 1 (a share of the samples), got " + fmt_number(v));
    return v;
  };
  f.random_fraction = fraction("random_fraction", f.random_fraction);
  f.chunk_fraction = fraction("chunk_fraction", f.chunk_fraction);
  f.chunk_samples = static_cast<std::size_t>(s.int_at_least("chunk_samples", static_cast<int>(f.chunk_samples), 1));
  f.glitch_k = s.get<double>("glitch_k", f.glitch_k);
  if (!(std::abs(f.glitch_k) <= 1e150)) s.fail("glitch_k", "must be finite and at most 1e150 in magnitude, got " + fmt_number(f.glitch_k));
  s.finish();
  return f;
}

// scan.detectors: a list of {offset_deg: [x, y], psi_deg, and any of the
// noise keys sigma2_k2, fknee_hz, alpha, fmin_hz}, each in place of the noise
// section's value for that detector (sim/detector.hpp; docs/experiments.md).
std::vector<DetectorSpec> parse_detectors(YamlSection& s) {
  const YAML::Node list = s.raw("detectors");
  if (!list.IsDefined() || list.IsNull()) return {DetectorSpec{}};
  if (!list.IsSequence() || list.size() == 0)
    s.fail("detectors", "expected a non-empty list of detectors, e.g. [{offset_deg: [0, 0], psi_deg: 0}]");
  constexpr std::size_t kMaxDetectors = 100000;
  if (list.size() > kMaxDetectors)
    s.fail("detectors", "has " + std::to_string(list.size()) + " detectors, more than " +
                            std::to_string(kMaxDetectors));
  std::vector<DetectorSpec> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    YamlSection d(list[k], s.path_of("detectors[" + std::to_string(k) + "]"), s.file());
    DetectorSpec det;
    const std::vector<double> offset = d.number_list("offset_deg", {0.0, 0.0});
    if (offset.size() != 2) d.fail("offset_deg", "expected [x, y] in degrees, got " + std::to_string(offset.size()) + " numbers");
    // Up to 10°: the polariser angle is not transported to the detector's
    // position (sim/detector.hpp), an error of order offset² in radians.
    for (double o : offset)
      if (!(std::abs(o) <= 10)) d.fail("offset_deg", "each offset must be within ±10 degrees, got " + fmt_number(o));
    det.pointing.offset_x_deg = offset[0];
    det.pointing.offset_y_deg = offset[1];
    det.pointing.psi_deg = d.get<double>("psi_deg", 0.0);
    if (!(std::abs(det.pointing.psi_deg) <= 360)) d.fail("psi_deg", "must be within ±360, got " + fmt_number(det.pointing.psi_deg));
    if (d.has("sigma2_k2")) det.sigma2_k2 = d.positive("sigma2_k2", 0);
    if (d.has("fknee_hz")) det.fknee_hz = d.non_negative("fknee_hz", 0);
    if (d.has("alpha")) {
      det.alpha = d.positive("alpha", 0);
      if (*det.alpha > 8) d.fail("alpha", "must be <= 8 (a slope of 1/f^alpha), got " + fmt_number(*det.alpha));
    }
    if (d.has("fmin_hz")) det.fmin_hz = d.non_negative("fmin_hz", 0);
    d.finish();
    out.push_back(det);
  }
  return out;
}

ScanSpec parse_scan(YamlSection s) {
  ScanSpec scan;
  scan.type = s.one_of("type", scan.type, {"grid", "small_circles", "big_circles"});
  try {
    scan.polariser = sim::polariser_from_string(s.get<std::string>("polariser", "fast"));
  } catch (const std::invalid_argument& e) {
    s.fail("polariser", std::string(e.what()) + ", got \"" + s.get<std::string>("polariser", "") + "\"");
  }
  scan.circles = scan.type == "big_circles" ? sim::CircleScanParams::big_circles() : sim::CircleScanParams::small_circles();
  scan.nside = s.int_at_least("nside", scan.type == "grid" ? scan.grid.nside : scan.circles.nside, 1);
  if ((scan.nside & (scan.nside - 1)) != 0 || scan.nside > 8192)
    s.fail("nside", "must be a power of two up to 8192, got " + std::to_string(scan.nside));
  scan.sample_rate_hz = s.positive("sample_rate_hz", scan.sample_rate_hz);

  auto& g = scan.grid;
  g.nside = scan.nside;
  g.sample_rate_hz = scan.sample_rate_hz;
  g.scan_speed_deg_s = s.positive("scan_speed_deg_s", g.scan_speed_deg_s);
  YamlSection grid = s.section("grid");
  g.patch_deg = grid.positive("patch_deg", g.patch_deg);
  if (g.patch_deg > 90) grid.fail("patch_deg", "must be <= 90, got " + fmt_number(g.patch_deg));
  g.center_lon_deg = grid.get<double>("center_lon_deg", g.center_lon_deg);
  g.center_lat_deg = grid.get<double>("center_lat_deg", g.center_lat_deg);
  if (std::abs(g.center_lat_deg) + g.patch_deg / 2 > 89)
    grid.fail("center_lat_deg", "|center_lat_deg| + patch_deg / 2 must be <= 89 (the patch stays clear of the "
                                "poles), got " + fmt_number(std::abs(g.center_lat_deg) + g.patch_deg / 2));
  g.lines = grid.int_at_least("lines", g.lines, 1);
  g.passes = grid.int_at_least("passes", g.passes, 1);
  grid.finish();

  auto& c = scan.circles;
  c.nside = scan.nside;
  YamlSection cs = s.section("circles");
  c.circles = cs.int_at_least("count", c.circles, 1);
  c.revolutions = cs.int_at_least("revolutions", c.revolutions, 1);
  c.samples_per_revolution = static_cast<std::size_t>(
      cs.int_at_least("samples_per_revolution", static_cast<int>(c.samples_per_revolution), 8));
  c.radius_deg = cs.positive("radius_deg", c.radius_deg);
  if (c.radius_deg > 89) cs.fail("radius_deg", "must be <= 89, got " + fmt_number(c.radius_deg));
  if (scan.type != "grid" && s.has("scan_speed_deg_s")) {
    // A circle's speed sets its samples per revolution: the circle is
    // 360° · sin(radius) long on the sky, covered at speed / rate per sample.
    const double derived = sim::circle_length_deg(c.radius_deg) * scan.sample_rate_hz / g.scan_speed_deg_s;
    // Refused before rounding: a rate of 1e12 Hz would round past a long.
    if (!(derived <= 2e9))
      s.fail("scan_speed_deg_s", "gives " + fmt_number(derived) + " samples per revolution at circles.radius_deg = " +
                                     fmt_number(c.radius_deg) + " and sample_rate_hz = " +
                                     fmt_number(scan.sample_rate_hz) + " (at most 2e9): speed it up");
    const auto spr = static_cast<long>(std::lround(derived));
    if (spr < 8)
      s.fail("scan_speed_deg_s", "gives " + std::to_string(spr) + " samples per revolution at circles.radius_deg = " +
                                     fmt_number(c.radius_deg) + " and sample_rate_hz = " +
                                     fmt_number(scan.sample_rate_hz) + " (at least 8): slow it down");
    if (cs.has("samples_per_revolution") && static_cast<long>(c.samples_per_revolution) != spr)
      s.fail("scan_speed_deg_s", fmt_number(g.scan_speed_deg_s) + " deg/s gives " + std::to_string(spr) +
                                     " samples per revolution, but scan.circles.samples_per_revolution is " +
                                     std::to_string(c.samples_per_revolution) + ": give one of the two");
    c.samples_per_revolution = static_cast<std::size_t>(spr);
  }
  c.centres_span_deg = cs.non_negative("centres_span_deg", c.centres_span_deg);
  if (c.centres_span_deg > 360) cs.fail("centres_span_deg", "must be <= 360, got " + fmt_number(c.centres_span_deg));
  c.first_centre_lon_deg = cs.get<double>("first_centre_lon_deg", c.first_centre_lon_deg);
  c.layout = cs.one_of("layout", "spread", {"spread", "consecutive"}) == "spread" ? sim::CircleLayout::spread
                                                                                : sim::CircleLayout::consecutive;
  c.pattern_circles = cs.int_at_least("pattern_circles", c.pattern_circles, 1);
  if (c.layout == sim::CircleLayout::consecutive && c.pattern_circles < c.circles)
    cs.fail("pattern_circles", "must be >= scan.circles.count (" + std::to_string(c.circles) + ") with layout " +
                                   "consecutive, got " + std::to_string(c.pattern_circles));
  c.interval_per_circle = cs.get<bool>("interval_per_circle", c.interval_per_circle);
  cs.finish();
  scan.flags = parse_flags(s.section("flags"));
  scan.detectors = parse_detectors(s);
  // The size in doubles, before any size_t product can wrap or a plan loop
  // over it can run for hours: above kMaxSamples no machine holds the TOD.
  const double reps = sim::scan_repetitions(scan.polariser);
  const double samples =
      scan.type == "grid"
          ? reps * g.passes * g.lines * std::max(1.0, std::round(g.patch_deg * g.sample_rate_hz / g.scan_speed_deg_s))
          : reps * c.circles * c.revolutions * static_cast<double>(c.samples_per_revolution);
  const double all_detectors = samples * static_cast<double>(scan.detectors.size());
  if (all_detectors > kMaxSamples) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g samples (%.3g TB of TOD alone)", all_detectors, all_detectors * 8 / 1e12);
    s.fail(samples <= kMaxSamples ? "detectors" : scan.type == "grid" ? "grid" : "circles",
           "gives " + std::string(text) + ", more than the 1e13 an experiment may have: shrink the scan");
  }
  s.finish();
  return scan;
}

NoiseSpec parse_noise(YamlSection s) {
  NoiseSpec n;
  n.enabled = s.get<bool>("enabled", n.enabled);
  n.sigma2_k2 = s.positive("sigma2_k2", n.sigma2_k2);
  n.alpha = s.positive("alpha", n.alpha);
  if (n.alpha > 8) s.fail("alpha", "must be <= 8 (a slope of 1/f^alpha), got " + fmt_number(n.alpha));
  n.fmin_hz = s.non_negative("fmin_hz", n.fmin_hz);
  n.fknee_list = s.number_list("fknee_hz", {n.fknee_hz});
  for (double f : n.fknee_list)
    if (!(f >= 0)) s.fail("fknee_hz", "must be >= 0, got " + fmt_number(f));  // 0: white noise
  n.fknee_hz = n.fknee_list.front();
  n.fknee_cycle = s.one_of("fknee_cycle", "interval", {"interval", "circle_and_repetition"}) == "interval"
                      ? FkneeCycle::interval
                      : FkneeCycle::circle_and_repetition;
  n.realisation = s.get<uint64_t>("realisation", n.realisation);
  n.realisations = s.int_at_least("realisations", n.realisations, 1);
  // Neither realisation + k nor an a posteriori prior's 2⁴⁰ + realisation
  // may wrap past 2⁶⁴ − 1 (to a realisation already drawn, issue 31).
  const uint64_t most = UINT64_MAX - kPriorRealisation - static_cast<uint64_t>(n.realisations - 1);
  if (n.realisation > most)
    s.fail("realisation", "must be at most " + std::to_string(most) +
                              " (2^64 - 1 - 2^40 - (noise.realisations - 1): the prior solves' noise is realisation "
                              "2^40 + r), got " + std::to_string(n.realisation));
  s.finish();
  return n;
}

SkySpec parse_sky(YamlSection s, const std::string& data_root) {
  SkySpec k;
  k.enabled = s.get<bool>("enabled", k.enabled);
  k.nside = s.int_at_least("nside", k.nside, 1);
  if ((k.nside & (k.nside - 1)) != 0 || k.nside > 8192)
    s.fail("nside", "must be a power of two up to 8192, got " + std::to_string(k.nside));
  k.lmax = s.int_at_least("lmax", k.lmax, 0);
  k.fwhm_arcmin = s.non_negative("fwhm_arcmin", k.fwhm_arcmin);
  k.seed = s.get<uint64_t>("seed", k.seed);
  k.cl_file = s.get<std::string>("cl_file", k.cl_file);
  if (k.enabled) {
    k.cl_file = resolve_file(s, "cl_file", k.cl_file, data_root);
    check_cl_table(s, k.cl_file, k.lmax > 0 ? k.lmax : 2 * k.nside);
  }
  s.finish();
  return k;
}

SolverSpec parse_solver(YamlSection s) {
  SolverSpec v;
  v.preconditioner = s.one_of("preconditioner", v.preconditioner, {"none", "bd", "two_level"});
  const bool two_level = v.preconditioner == "two_level";
  if (two_level && !s.has("coarse_space"))
    s.fail("coarse_space",
           "missing: solver.preconditioner two_level needs a_priori | a_posteriori | a_posteriori_cg | a_posteriori_restart");
  // With bd the coarse space is checked but not used, so that a sweep over the
  // preconditioner can keep one coarse_space for its two_level points.
  v.coarse_space = s.one_of("coarse_space", two_level ? "" : "none",
                            {"none", "a_priori", "a_posteriori", "a_posteriori_cg", "a_posteriori_restart"});
  if (two_level && v.coarse_space == "none")
    s.fail("coarse_space",
           "two_level needs a_priori | a_posteriori | a_posteriori_cg | a_posteriori_restart, got \"none\"");
  if (!two_level) v.coarse_space = "none";
  v.rank = s.int_at_least("rank", v.rank, 0);
  v.eps_tol = s.positive("eps_tol", v.eps_tol);
  v.variant = s.one_of("variant", v.variant, {"adef1", "adef2"});
  v.coarse_storage = s.one_of("coarse_storage", v.coarse_storage, {"auto", "float32", "float64"});
  v.start = s.one_of("start", v.start, {"deflated", "zero"});
  v.a_priori_columns = s.one_of("a_priori_columns", v.a_priori_columns, {"auto", "hit_fractions", "binned"});
  v.krylov_steps = s.int_at_least("krylov_steps", v.krylov_steps, 1);
  v.harvest_iterations = s.int_at_least("harvest_iterations", v.harvest_iterations, 1);
  v.az_from_krylov = s.get<bool>("az_from_krylov", v.az_from_krylov);
  v.prior_vectors = s.one_of("prior_vectors", v.prior_vectors, {"kept", "regenerated"});
  if (!two_level) v.prior_vectors = "kept";  // as coarse_space: a sweep over the preconditioner shares it
  if (v.prior_vectors == "regenerated" && v.coarse_space != "a_posteriori_cg")
    s.fail("prior_vectors", "regenerated is for coarse_space a_posteriori_cg (the Lanczos vectors of a PCG prior), "
                            "got coarse_space \"" + v.coarse_space + "\"");
  v.refine_solves = s.int_at_least("refine_solves", v.refine_solves, 0);
  if (!two_level) v.refine_solves = 0;  // as coarse_space: a sweep over the preconditioner shares it
  if (v.refine_solves > 0 && (v.coarse_space != "a_posteriori_cg" || !v.az_from_krylov))
    s.fail("refine_solves", "refines the coarse space a_posteriori_cg with az_from_krylov: true (its A Z_D from the "
                            "Krylov products), got coarse_space \"" + v.coarse_space + "\"" +
                                (v.az_from_krylov ? "" : " and az_from_krylov: false"));
  v.series_prior = s.one_of("series_prior", v.series_prior, {"first_solve", "noise"});
  if (!two_level) v.series_prior = "first_solve";  // as coarse_space: a sweep over the preconditioner shares it
  if (v.series_prior != "first_solve" && v.coarse_space != "a_posteriori_cg")
    s.fail("series_prior", "chooses where a_posteriori_cg's Z_D comes from in a series, got coarse_space \"" +
                               v.coarse_space + "\"");
  v.reference_tolerance = s.non_negative("reference_tolerance", v.reference_tolerance);
  if (v.reference_tolerance >= 1)
    s.fail("reference_tolerance", "must be < 1, got " + fmt_number(v.reference_tolerance));
  v.tolerance = s.positive("tolerance", v.tolerance);
  if (v.tolerance >= 1) s.fail("tolerance", "must be < 1, got " + fmt_number(v.tolerance));
  v.prior_tolerance = s.non_negative("prior_tolerance", v.prior_tolerance);
  if (v.prior_tolerance >= 1) s.fail("prior_tolerance", "must be < 1, got " + fmt_number(v.prior_tolerance));
  v.max_iterations = s.int_at_least("max_iterations", v.max_iterations, 1);
  v.stagnation_window = s.int_at_least("stagnation_window", v.stagnation_window, 0);
  v.lambda_t = s.int_at_least("lambda_t", v.lambda_t, 0);
  v.apodize = s.get<bool>("apodize", v.apodize);
  v.rcond_threshold = s.non_negative("rcond_threshold", v.rcond_threshold);
  if (v.rcond_threshold >= 1) s.fail("rcond_threshold", "must be < 1, got " + fmt_number(v.rcond_threshold));
  v.fft_block = s.int_at_least("fft_block", v.fft_block, 0);
  if (v.fft_block != 0 && ((v.fft_block & (v.fft_block - 1)) != 0 || v.fft_block <= 2 * v.lambda_t))
    s.fail("fft_block", "must be 0 (automatic) or a power of two above 2·lambda_t = " + std::to_string(2 * v.lambda_t) +
                            ", got " + std::to_string(v.fft_block));
  v.fft_planning = s.one_of("fft_planning", v.fft_planning, {"estimate", "measure", "patient"});
  v.fft_wisdom = s.get<std::string>("fft_wisdom", v.fft_wisdom);
  if (!v.fft_wisdom.empty()) {
    // The file is written there after a run: a folder that does not exist
    // would make every run plan again, silently (issue 31).
    const fs::path folder = fs::path(v.fft_wisdom).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::is_directory(folder, ec))
      s.fail("fft_wisdom", "its folder " + folder.string() + (fs::exists(folder, ec) ? " is not a folder" : " does not exist") +
                               ": the wisdom file could never be written there, got " + v.fft_wisdom);
  }
  // auto (0): chosen per process at start-up (experiments/spec/thread_count.hpp).
  if (s.has("threads") && s.raw("threads").IsScalar() && s.raw("threads").Scalar() == "auto") {
    v.threads = 0;
  } else if (s.has("threads")) {
    v.threads = s.int_at_least("threads", v.threads, 1);
  }
  s.finish();
  return v;
}

// Parses the run-level sections of a tree (sweep already applied).
RunSpec parse_run(const YAML::Node& root, const std::string& file, const std::string& data_root) {
  YamlSection top(root, "", file);
  RunSpec r;
  r.seed = top.get<uint64_t>("seed", 1);
  r.scan = parse_scan(top.section("scan"));
  r.noise = parse_noise(top.section("noise"));
  r.sky = parse_sky(top.section("sky"), data_root);
  if (r.sky.seed == 0) r.sky.seed = r.seed;
  if (r.sky.enabled && r.sky.nside < r.scan.nside)
    throw SpecError(file, "sky.nside", "must be >= scan.nside = " + std::to_string(r.scan.nside) + ", got " +
                                           std::to_string(r.sky.nside));
  r.solver = parse_solver(top.section("solver"));
  return r;
}

// A run on imported data: the manifest replaces what the scan, noise and sky
// sections would have simulated; the solver keys that need a simulation are refused.
void apply_input(RunSpec& r, const InputSpec& in, const std::string& file) {
  if (r.noise.realisations != 1)
    throw SpecError(file, "noise.realisations", "must be 1 with input.dir (the input holds one TOD), got " +
                                                    std::to_string(r.noise.realisations));
  if (r.solver.coarse_space == "a_posteriori" || r.solver.coarse_space == "a_posteriori_cg")
    throw SpecError(file, "solver.coarse_space",
                    "\"" + r.solver.coarse_space +
                        "\" needs a simulated noise-only previous system, which input.dir does not have "
                        "(a_priori works)");
  r.input = in;
  r.scan.nside = in.nside;
  r.scan.sample_rate_hz = in.sample_rate_hz > 0 ? in.sample_rate_hz : r.scan.sample_rate_hz;
  // The export's rows are what they are; rows built from a fitted model
  // (input.noise_fit) take the run's own solver.lambda_t.
  if (in.noise_models.empty()) r.solver.lambda_t = in.lambda_t;
  const int fb = r.solver.fft_block;
  if (fb != 0 && fb <= 2 * r.solver.lambda_t)
    throw SpecError(file, "solver.fft_block", "must be 0 (automatic) or a power of two above 2·lambda_t = " +
                                                  std::to_string(2 * r.solver.lambda_t) +
                                                  (in.noise_models.empty() ? " (lambda_t of " + in.manifest + ")" : "") +
                                                  ", got " + std::to_string(fb));
}

}  // namespace

std::string case_of(const std::string& scan_type) {
  if (scan_type == "grid") return "1";
  if (scan_type == "small_circles") return "2";
  if (scan_type == "big_circles") return "3";
  return "-";
}

void apply_override(YAML::Node& root, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SpecError(file, "", "--set expects key.path=value, got \"" + assignment + "\"");
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw SpecError(file, path, "value is not valid YAML: " + e.msg);
  }
  check_yaml_tree(value, "--set " + assignment, path);  // a key twice, or an alias bomb, in the value
  // Sweep keys are whole key paths: "sweep.noise.fknee_hz" sets sweep["noise.fknee_hz"].
  if (path.rfind("sweep.", 0) == 0 && path.size() > 6) {
    YAML::Node sweep = root["sweep"];
    if (sweep.IsDefined() && !sweep.IsNull() && !sweep.IsMap()) throw SpecError(file, "sweep", "is not a section");
    root["sweep"][path.substr(6)] = value;
    return;
  }
  set_path(root, path, value, file);
}

namespace {

// scan.grid or scan.circles given (in the file, a --set or a sweep) while no
// run of the experiment has a scan of that kind: its keys would be parsed and
// never read. A sweep over scan.type may keep both sections.
void refuse_unused_scan_sections(const YAML::Node& root, const ExperimentSpec& spec, const std::string& file) {
  if (spec.runs.empty() || spec.runs.front().input.enabled()) return;
  bool any_grid = false, any_circles = false;
  for (const auto& r : spec.runs) (r.scan.type == "grid" ? any_grid : any_circles) = true;
  const std::string types = any_grid ? "grid" : spec.runs.front().scan.type;
  for (const auto& [section, used] : {std::pair{std::string("grid"), any_grid}, std::pair{std::string("circles"), any_circles}}) {
    if (used) continue;
    std::string where;
    const YAML::Node scan = root["scan"];
    if (scan.IsMap() && scan[section].IsDefined() && !scan[section].IsNull()) where = "scan." + section;
    for (const auto& k : spec.swept_keys)
      if (where.empty() && k.rfind("scan." + section + ".", 0) == 0) where = "sweep." + k;
    if (!where.empty())
      throw SpecError(file, where,
                      "given, but no run uses a " + std::string(section == "grid" ? "grid" : "circle") +
                          " scan (scan.type is " + types + " in every run): remove it or change scan.type");
  }
}

}  // namespace

ExperimentSpec parse_experiment(YAML::Node root, const std::string& file, const std::string& data_root) {
  if (!root.IsMap()) throw SpecError(file, "", "expected a mapping at the top level");
  ExperimentSpec spec;
  spec.source_file = file;
  YamlSection top(root, "", file);
  spec.name = top.get<std::string>("name", "");
  if (spec.name.empty()) top.fail("name", "missing: every experiment needs a name (its results folder)");
  if (spec.name.find_first_of("/\\") != std::string::npos || spec.name == "." || spec.name == "..")
    top.fail("name", "must be a plain folder name, got \"" + spec.name + "\"");
  spec.description = top.get<std::string>("description", "");
  spec.mode = top.one_of("mode", spec.mode, {"solve", "sizes", "inputs", "noise_filter"});
  YamlSection out = top.section("output");
  spec.output.plots = out.get<bool>("plots", spec.output.plots);
  spec.output.spectrum_steps = out.int_at_least("spectrum_steps", spec.output.spectrum_steps, 0);
  spec.output.maps = out.get<bool>("maps", spec.output.maps);
  spec.output.products = out.get<bool>("products", spec.output.products);
  if (spec.output.products) spec.output.maps = true;  // the products are columns of the map's file
  out.finish();
  YamlSection mpi = top.section("mpi");
  spec.mpi_groups = mpi.int_at_least("groups", spec.mpi_groups, 1);
  mpi.finish();
  InputSpec input;
  YamlSection in = top.section("input");
  if (top.has("input")) {
    const std::string dir = in.get<std::string>("dir", "");
    if (dir.empty()) in.fail("dir", "missing: the directory of an export (holding manifest.yaml)");
    if (!fs::is_directory(dir)) in.fail("dir", "not a directory: " + dir);
    input = read_manifest(dir);
    if (in.has("noise_fit"))
      read_noise_fit(input, in.get<std::string>("noise_fit", ""), file, in.path_of("noise_fit"));
    if (spec.mode != "solve")
      top.fail("mode", "must be solve with input.dir (sizes and inputs describe a simulated scan), got " + spec.mode);
  }
  in.finish();

  // The run-level sections are parsed once per point of the sweep.
  YAML::Node base = YAML::Clone(root);
  base.remove("sweep");
  base.remove("name");
  base.remove("description");
  base.remove("output");
  base.remove("mpi");
  base.remove("input");
  top.get<uint64_t>("seed", 1);  // marks the run-level keys as known to this section
  for (const char* s : {"scan", "noise", "sky", "solver"}) top.section(s);
  const SweepAxes sweep = top.has("sweep") ? parse_sweep_axes(root["sweep"], file, input.enabled()) : SweepAxes{};
  spec.swept_keys = sweep.keys;
  top.finish();
  const std::vector<SweepAxis>& axes = sweep.axes;
  std::vector<std::size_t> idx(axes.size(), 0);
  for (std::size_t k = 0; k < sweep.runs; ++k) {
    YAML::Node tree = YAML::Clone(base);
    std::string label;
    for (std::size_t a = 0; a < axes.size(); ++a)
      for (std::size_t j = 0; j < axes[a].keys.size(); ++j) {
        const YAML::Node& v = axes[a].points[idx[a]][j];
        set_path(tree, axes[a].keys[j], v, file);
        label += (label.empty() ? "" : " ") + axes[a].keys[j] + "=" + scalar_text(v);
      }
    RunSpec run;
    try {
      run = parse_run(tree, file, data_root);
      if (input.enabled()) apply_input(run, input, file);
    } catch (const SpecError& e) {
      if (label.empty()) throw;
      throw SpecError(file, e.key_path(), e.message() + " (in the sweep point " + label + ")");
    }
    run.index = static_cast<int>(k) + 1;
    run.label = label.empty() ? spec.name : label;
    spec.runs.push_back(run);
    for (std::size_t a = axes.size(); a-- > 0;) {  // last key fastest
      if (++idx[a] < axes[a].points.size()) break;
      idx[a] = 0;
    }
  }

  refuse_unused_scan_sections(root, spec, file);

  YAML::Emitter e;
  e << root;
  spec.resolved_yaml = e.c_str();
  return spec;
}

ExperimentSpec load_experiment(const std::string& file, const std::vector<std::string>& overrides,
                               const std::string& data_root) {
  // An experiment file is a few kilobytes; 16 MB of YAML would take minutes and gigabytes to parse.
  std::string why;
  const std::string text = read_input_file(file, kMaxExperimentBytes, why);
  if (!why.empty())
    throw SpecError(file, "", why == "is a directory, not a regular file" ? "is a directory, not an experiment file" : why);
  YAML::Node root = parse_yaml_document(text, file, "an experiment file");
  for (const auto& o : overrides) apply_override(root, o, file);
  try {
    return parse_experiment(root, file, data_root);
  } catch (const YAML::Exception& e) {  // what the checks above did not foresee: still the file's fault, named
    throw SpecError(file, "", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace mm::exp
