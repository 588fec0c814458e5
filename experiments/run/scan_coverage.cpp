#include "experiments/run/scan_coverage.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <array>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "experiments/run/make_scan.hpp"
#include "experiments/run/simulated_share.hpp"
#include "sim/noise.hpp"
#include "solver/block_diagonal.hpp"
#include "solver/inverse_noise.hpp"
#include "solver/pointing.hpp"

namespace mm::exp {

namespace {

// Σ w wᵀ N⁻¹_tt of one pixel (upper triangle II, IQ, IU, QQ, QU, UU) and its hits.
struct Accumulator {
  std::array<double, 6> block{};
  double hits = 0;
};

// N⁻¹_tt of an interval: the diagonal of its band-limited Toeplitz block, as
// the solve builds it (one row per distinct noise model and length).
class Diagonals {
 public:
  explicit Diagonals(const RunSpec& run) : run_(run) {}
  double of(std::size_t interval, std::size_t length) {
    const sim::NoiseParams np = interval_noise(run_, interval);
    const auto key = std::make_tuple(np.sigma2_k2, np.fknee_hz, np.alpha, np.fmin_hz, length);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    const InverseNoiseRowOptions opts{static_cast<std::size_t>(run_.solver.lambda_t), run_.solver.apodize};
    const double c0 = inverse_noise_row([&np](double f) { return np.psd(f); }, np.sample_rate_hz, length, opts)[0];
    return cache_[key] = c0;
  }

 private:
  const RunSpec& run_;
  std::map<std::tuple<double, double, double, double, std::size_t>, double> cache_;
};

void accumulate(const sim::Scan& scan, Diagonals& diagonals, std::unordered_map<int64_t, Accumulator>& pixels) {
  const std::vector<double> w = Pointing::polariser_weights(scan.psi_rad);  // cos 2ψ, sin 2ψ: the solve's formula
  for (std::size_t j = 0; j < scan.n_intervals(); ++j) {
    const std::size_t b = scan.interval_begin[j], e = scan.interval_begin[j + 1];
    const double c0 = diagonals.of(scan.first_interval + j, e - b);
    for (std::size_t t = b; t < e; ++t) {
      Accumulator& a = pixels[scan.pixels[t]];
      const double q = w[2 * t], u = w[2 * t + 1];
      a.block[0] += c0;
      a.block[1] += c0 * q;
      a.block[2] += c0 * u;
      a.block[3] += c0 * q * q;
      a.block[4] += c0 * q * u;
      a.block[5] += c0 * u * u;
      a.hits += 1;
    }
  }
}

}  // namespace

ScanCoverage scan_coverage(const RunSpec& run) {
  ScanCoverage c;
  const sim::ScanSize size = scan_size(run.scan);
  const double samples = static_cast<double>(size.samples);
  const double per_interval = samples / static_cast<double>(std::max<std::size_t>(1, size.intervals));
  if (samples > kMostCountedSamples || per_interval > kMostIntervalSamples) {
    c.counted = false;
    c.why_not = fmt::format("{:.3g} samples{}: more than check walks ({:.0e} in all, {:.0e} an interval)", samples,
                            size.intervals > 1 ? fmt::format(", {:.3g} an interval", per_interval) : std::string(),
                            kMostCountedSamples, kMostIntervalSamples);
    return c;
  }
  std::unordered_map<int64_t, Accumulator> pixels;
  pixels.reserve(size.pixels_estimate + size.pixels_estimate / 4);
  Diagonals diagonals(run);
  for (std::size_t j = 0; j < size.intervals; ++j) accumulate(make_scan_intervals(run.scan, j, j + 1), diagonals, pixels);
  c.observed = pixels.size();
  if (run.scan.polariser == sim::Polariser::none) return c;  // an I block is never singular once hit
  PixelBlocks blocks;
  blocks.n_stokes = 3;
  blocks.values.reserve(6 * pixels.size());
  for (const auto& [p, a] : pixels) {
    blocks.values.insert(blocks.values.end(), a.block.begin(), a.block.end());
    blocks.hits.push_back(a.hits);
  }
  for (char d : ill_conditioned_pixels(blocks, run.solver.rcond_threshold)) c.excluded += d ? 1 : 0;
  return c;
}

std::string excluded_pixels_warning(std::size_t excluded, std::size_t observed, double rcond_threshold) {
  const double percent = observed > 0 ? 100.0 * static_cast<double>(excluded) / static_cast<double>(observed) : 0.0;
  return fmt::format(
      "excluded {} of {} observed pixels ({:.1f} %, rcond < {}): they are seen at too few polariser angles for I, Q "
      "and U. Likely causes: tracks retraced fewer than 3 times under the medium polariser "
      "(scan.circles.revolutions, scan.grid.passes), too few crossing scans, the pixels at a small scan's edge, "
      "fewer than 3 detector angles (scan.detectors' psi_deg) under the fixed polariser, or, "
      "for imported data, its own angles; solver.rcond_threshold sets the cut",
      excluded, observed, percent, rcond_threshold);
}

}  // namespace mm::exp
