#include "experiments/spec/spec_hash.hpp"

#include <concepts>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "experiments/io/file_digest.hpp"

namespace mm::exp {

namespace {

std::string fmt17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

class Lines {
 public:
  Lines& operator()(const char* key, const std::string& v) {
    s_ << key << '=' << v << '\n';
    return *this;
  }
  Lines& operator()(const char* key, const char* v) { return (*this)(key, std::string(v)); }
  Lines& operator()(const char* key, double v) {
    return (*this)(key, fmt17(v));
  }
  Lines& operator()(const char* key, bool v) { return (*this)(key, v ? "true" : "false"); }
  template <std::integral T>
  Lines& operator()(const char* key, T v) {
    return (*this)(key, std::to_string(v));
  }
  std::string str() const { return s_.str(); }

 private:
  std::ostringstream s_;
};

}  // namespace

std::string canonical_run_text(const RunSpec& run, const OutputSpec& output) {
  Lines l;
  l("seed", run.seed);
  const ScanSpec& sc = run.scan;
  l("scan.type", sc.type)("scan.polariser", sim::to_string(sc.polariser))("scan.nside", sc.nside);
  l("scan.sample_rate_hz", sc.sample_rate_hz);
  // Only the parameters of the scan type in use: the others are parsed but
  // never read, so changing them changes nothing.
  if (sc.type == "grid") {
    const auto& g = sc.grid;
    l("scan.scan_speed_deg_s", g.scan_speed_deg_s)("scan.grid.patch_deg", g.patch_deg);
    l("scan.grid.center_lon_deg", g.center_lon_deg)("scan.grid.center_lat_deg", g.center_lat_deg);
    l("scan.grid.lines", g.lines)("scan.grid.passes", g.passes);
  } else {
    const auto& c = sc.circles;
    l("scan.circles.count", c.circles)("scan.circles.revolutions", c.revolutions);
    l("scan.circles.samples_per_revolution", c.samples_per_revolution)("scan.circles.radius_deg", c.radius_deg);
    l("scan.circles.centres_span_deg", c.centres_span_deg)("scan.circles.first_centre_lon_deg", c.first_centre_lon_deg);
    if (c.layout == sim::CircleLayout::consecutive)
      l("scan.circles.layout", "consecutive")("scan.circles.pattern_circles", c.pattern_circles);
    l("scan.circles.interval_per_circle", c.interval_per_circle);
  }
  if (const sim::FlagParams& f = run.scan.flags; f.any() || f.glitch_k != 0)  // older journals' hashes hold
    l("scan.flags.random_fraction", f.random_fraction)("scan.flags.chunk_fraction", f.chunk_fraction)(
        "scan.flags.chunk_samples", f.chunk_samples)("scan.flags.glitch_k", f.glitch_k);
  // One detector at the boresight with the noise section's model is the
  // scan without detectors: older journals' hashes hold.
  const auto& dets = run.scan.detectors;
  const bool plain = dets.size() == 1 && dets[0].pointing.at_boresight() && dets[0].pointing.psi_deg == 0 &&
                     !dets[0].sigma2_k2 && !dets[0].fknee_hz && !dets[0].alpha && !dets[0].fmin_hz;
  for (std::size_t d = 0; !plain && d < dets.size(); ++d) {
    const DetectorSpec& e = dets[d];
    l("scan.detectors.offset_x_deg", e.pointing.offset_x_deg)("scan.detectors.offset_y_deg", e.pointing.offset_y_deg);
    l("scan.detectors.psi_deg", e.pointing.psi_deg);
    // An absent value is the noise section's, itself in the text below.
    l("scan.detectors.sigma2_k2", e.sigma2_k2 ? fmt17(*e.sigma2_k2) : "-");
    l("scan.detectors.fknee_hz", e.fknee_hz ? fmt17(*e.fknee_hz) : "-");
    l("scan.detectors.alpha", e.alpha ? fmt17(*e.alpha) : "-")("scan.detectors.fmin_hz", e.fmin_hz ? fmt17(*e.fmin_hz) : "-");
  }
  const NoiseSpec& n = run.noise;
  l("noise.enabled", n.enabled)("noise.sigma2_k2", n.sigma2_k2);
  if (n.alpha != 2.0 || n.fmin_hz != 0.0) l("noise.alpha", n.alpha)("noise.fmin_hz", n.fmin_hz);  // older hashes hold
  for (double f : n.fknee_list) l("noise.fknee_hz", f);
  if (n.fknee_cycle != FkneeCycle::interval) l("noise.fknee_cycle", "circle_and_repetition");
  l("noise.realisation", n.realisation)("noise.realisations", n.realisations);
  const SkySpec& k = run.sky;
  l("sky.enabled", k.enabled);
  if (k.enabled) {
    l("sky.cl_file", k.cl_file)("sky.nside", k.nside)("sky.lmax", k.lmax)("sky.fwhm_arcmin", k.fwhm_arcmin);
    l("sky.seed", k.seed);
  }
  // N⁻¹ from a fitted model: the table's text is the model (the export
  // itself is the same whatever the noise model, as it was before).
  if (!run.input.noise_fit.empty()) l("input.noise_fit", text_digest(run.input.noise_fit_text));
  const SolverSpec& v = run.solver;
  l("solver.preconditioner", v.preconditioner)("solver.coarse_space", v.coarse_space)("solver.rank", v.rank);
  l("solver.eps_tol", v.eps_tol)("solver.variant", v.variant)("solver.coarse_storage", v.coarse_storage)("solver.krylov_steps", v.krylov_steps);
  l("solver.a_priori_columns", v.a_priori_columns);
  l("solver.start", v.start)("solver.harvest_iterations", v.harvest_iterations)("solver.az_from_krylov", v.az_from_krylov);
  l("solver.reference_tolerance", v.reference_tolerance)("solver.tolerance", v.tolerance);
  if (v.prior_tolerance != 0) l("solver.prior_tolerance", v.prior_tolerance);
  if (v.prior_vectors != "kept") l("solver.prior_vectors", v.prior_vectors);  // older journals' hashes hold
  if (v.refine_solves != 0) l("solver.refine_solves", v.refine_solves);
  if (v.series_prior != "first_solve") l("solver.series_prior", v.series_prior);
  l("solver.max_iterations", v.max_iterations)("solver.stagnation_window", v.stagnation_window);
  l("solver.lambda_t", v.lambda_t)("solver.apodize", v.apodize)("solver.rcond_threshold", v.rcond_threshold);
  l("solver.fft_block", v.fft_block)("solver.fft_planning", v.fft_planning)("solver.fft_wisdom", v.fft_wisdom);
  // solver.threads is not hashed: like the process count it is where the run
  // ran, not what it solves, and a --resume on a machine with other cores
  // should not solve everything again (issue 31). The threads change only
  // the order of the map's partial sums (round-off); runs.tsv records them.
  l("output.spectrum_steps", output.spectrum_steps)("output.maps", output.maps);
  if (output.products) l("output.products", true);  // older journals' hashes hold
  return l.str();
}

std::string spec_hash(const RunSpec& run, const OutputSpec& output) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bits: stable across builds and platforms
  for (const unsigned char c : canonical_run_text(run, output)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace mm::exp
