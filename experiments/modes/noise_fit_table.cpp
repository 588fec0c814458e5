#include "experiments/modes/noise_fit_table.hpp"

#include <healpix_cxx/healpix_map.h>
#include <healpix_cxx/healpix_map_fitsio.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "experiments/io/input_file.hpp"
#include "experiments/io/npy_file.hpp"
#include "experiments/io/problem_import.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/validate_problem.hpp"
#include "experiments/spec/spec_error.hpp"
#include "sim/noise_fit.hpp"
#include "solver/pointing.hpp"

namespace mm::exp {

namespace {

// A table of a million intervals is about 150 MB; a larger file is not one.
constexpr std::size_t kMaxTableBytes = std::size_t{1} << 28;

// The map m to subtract, (n_stokes) full-sky RING maps at the export's nside.
std::vector<Healpix_Map<double>> read_map(const std::string& path, const InputSpec& in) {
  std::vector<Healpix_Map<double>> maps(static_cast<std::size_t>(in.n_stokes));
  try {
    for (int k = 0; k < in.n_stokes; ++k) read_Healpix_map_from_fits(path, maps[static_cast<std::size_t>(k)], k + 1);
  } catch (const PlanckError& e) {
    throw DataError("--map " + path + ": cannot be read as a HEALPix map with " + std::to_string(in.n_stokes) +
                    " column(s) (" + e.what() + ")");
  }
  for (auto& m : maps) {
    if (m.Nside() != in.nside)
      throw DataError("--map " + path + ": nside " + std::to_string(m.Nside()) + ", the export's is " +
                      std::to_string(in.nside));
    if (m.Scheme() == NEST) m.swap_scheme();
  }
  return maps;
}

}  // namespace

const std::vector<std::string>& noise_fit_columns() {
  static const std::vector<std::string> c{"interval", "begin",    "end",         "sigma2_k2",   "sigma2_k2_err",
                                          "fknee_hz", "fknee_hz_err", "alpha", "alpha_err", "filled_samples",
                                          "converged"};
  return c;
}

std::size_t write_noise_fit(const NoiseFitRequest& request) {
  const InputSpec in = read_manifest(request.dir);
  if (!(in.sample_rate_hz > 0))
    throw DataError(in.manifest + ": sample_rate_hz is not given: the fit needs the sampling rate");
  const auto bounds = read_npy_int(in.interval_file, read_npy_header(in.interval_file), 0, in.intervals);  // (K × 2)
  const NpyHeader th = read_npy_header(in.tod);
  std::vector<Healpix_Map<double>> maps;
  const NpyHeader ph = read_npy_header(in.pixels);  // flagged samples are gaps, with or without a map
  NpyHeader wh;
  if (!request.map.empty()) {
    maps = read_map(request.map, in);
    wh = read_npy_header(in.weights);
  }
  const auto ns = static_cast<std::size_t>(in.n_stokes);
  TsvTable table(noise_fit_columns());
  for (std::size_t j = 0; j < in.intervals; ++j) {
    const auto b = static_cast<std::size_t>(bounds[2 * j]), e = static_cast<std::size_t>(bounds[2 * j + 1]);
    std::vector<double> r = read_npy_f8(in.tod, th, b, e);
    const auto pixels = read_npy_int(in.pixels, ph, b, e);
    // With a map, r = d − P m with the export's own weights (1, cos 2ψ, sin 2ψ).
    std::vector<double> w;
    if (!maps.empty()) w = read_npy_f8(in.weights, wh, b, e);  // ((e − b) × n_stokes)
    std::vector<char> gap(r.size(), 0);
    for (std::size_t t = 0; t < r.size(); ++t) {
      if (pixels[t] == kFlaggedPixel) {  // a glitch or a cut: not noise
        gap[t] = 1;
        continue;
      }
      if (maps.empty()) continue;
      double s = 0;
      for (std::size_t k = 0; k < ns && !gap[t]; ++k) {
        const double m = maps[k][static_cast<int>(pixels[t])];
        if (!std::isfinite(m) || m == Healpix_undef) gap[t] = 1;
        else s += w[t * ns + k] * m;
      }
      if (!gap[t]) r[t] -= s;
    }
    sim::NoiseFit fit;
    std::size_t filled = 0;
    try {
      fit = sim::fit_noise_with_gaps(r, gap, in.sample_rate_hz, request.fmax_hz, &filled);
    } catch (const std::invalid_argument& ex) {
      throw DataError("interval " + std::to_string(j) + " [" + std::to_string(b) + ", " + std::to_string(e) +
                      "): " + ex.what());
    }
    table.add({std::to_string(j), std::to_string(b), std::to_string(e), fmt_double(fit.params.sigma2_k2),
               fmt_double(fit.sigma2_error), fmt_double(fit.params.fknee_hz), fmt_double(fit.fknee_error),
               fmt_double(fit.params.alpha), fmt_double(fit.alpha_error), std::to_string(filled),
               fit.converged ? "true" : "false"});
    spdlog::info("interval {}/{}: sigma2 {:.4g} K^2, f_knee {:.4g} Hz, alpha {:.3g}{}", j + 1, in.intervals,
                 fit.params.sigma2_k2, fit.params.fknee_hz, fit.params.alpha, fit.converged ? "" : " (not converged)");
  }
  table.write(request.out);
  return in.intervals;
}

void read_noise_fit(InputSpec& in, const std::string& path, const std::string& file, const std::string& key) {
  auto fail = [&](const std::string& why) -> void { throw SpecError(file, key, path + ": " + why); };
  if (const std::string why = input_file_problem(path, kMaxTableBytes); !why.empty()) fail(why);
  std::ifstream stream(path, std::ios::binary);
  const std::string text(std::istreambuf_iterator<char>(stream), {});
  if (!stream && !stream.eof()) fail("cannot be read");
  std::istringstream f(text);
  if (!(in.sample_rate_hz > 0)) fail("the export's manifest gives no sample_rate_hz, which the noise model needs");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, '\t');) head.push_back(line);
  const auto& want = noise_fit_columns();
  if (head != want) fail("its header is not that of a noise fit table (columns interval, begin, end, sigma2_k2, …)");
  const auto bounds = read_npy_int(in.interval_file, read_npy_header(in.interval_file), 0, in.intervals);
  std::vector<sim::NoiseParams> out;
  for (std::size_t row = 1; std::getline(f, line); ++row) {
    std::vector<std::string> cells;
    for (std::stringstream ss(line); std::getline(ss, line, '\t');) cells.push_back(line);
    const std::string where = "row " + std::to_string(row);
    if (cells.size() != want.size()) fail(where + " has " + std::to_string(cells.size()) + " cells, expected " + std::to_string(want.size()));
    auto number = [&](std::size_t c) {
      std::size_t used = 0;
      double v = std::nan("");
      try {
        v = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cells[c].size() || !std::isfinite(v)) fail(where + ": " + want[c] + " = " + cells[c] + ": expected a finite number");
      return v;
    };
    const std::size_t j = out.size();
    if (j >= in.intervals) fail("has more rows than the export's " + std::to_string(in.intervals) + " intervals");
    if (number(0) != static_cast<double>(j) || number(1) != static_cast<double>(bounds[2 * j]) ||
        number(2) != static_cast<double>(bounds[2 * j + 1]))
      fail(where + " is interval " + cells[0] + " [" + cells[1] + ", " + cells[2] + "), the export's interval " +
           std::to_string(j) + " is [" + std::to_string(bounds[2 * j]) + ", " + std::to_string(bounds[2 * j + 1]) +
           "): a fit of other data?");
    sim::NoiseParams np{number(3), number(5), in.sample_rate_hz, number(7), 0.0};
    if (!(np.sigma2_k2 > 0)) fail(where + ": sigma2_k2 must be > 0, got " + cells[3]);
    if (!(np.fknee_hz >= 0)) fail(where + ": fknee_hz must be >= 0, got " + cells[5]);
    if (!(np.alpha > 0 && np.alpha <= 8)) fail(where + ": alpha must be in (0, 8], got " + cells[7]);
    out.push_back(np);
  }
  if (out.size() != in.intervals)
    fail("has " + std::to_string(out.size()) + " rows, the export has " + std::to_string(in.intervals) + " intervals");
  in.noise_fit = path;
  in.noise_fit_text = text;
  in.noise_models = std::move(out);
}

}  // namespace mm::exp
