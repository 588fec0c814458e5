#include "experiments/modes/noise_filter_figure.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "experiments/io/tsv_table.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/run/simulated_share.hpp"
#include "plots/gnuplot.hpp"
#include "sim/noise.hpp"
#include "solver/inverse_noise.hpp"

namespace mm::exp {
namespace {

// S(f) of a first row c_0 … c_λ (already band-limited and apodized).
double implied_inverse_psd(const std::vector<double>& row, double f_hz, double t_samp) {
  double s = row[0];
  const double w = 2 * std::numbers::pi * f_hz * t_samp;
  for (std::size_t k = 1; k < row.size(); ++k) s += 2 * row[k] * std::cos(w * static_cast<double>(k));
  return s;
}

// One colour per distinct λ_T, so that a row and its apodized twin match.
int colour_of(const ExperimentSpec& spec, const RunSpec& run) {
  std::vector<int> seen;
  for (const RunSpec& r : spec.runs)
    if (std::find(seen.begin(), seen.end(), r.solver.lambda_t) == seen.end()) seen.push_back(r.solver.lambda_t);
  return static_cast<int>(std::find(seen.begin(), seen.end(), run.solver.lambda_t) - seen.begin()) + 1;
}

std::string run_title(const RunSpec& run) {
  return "λ_T = " + std::to_string(run.solver.lambda_t) + (run.solver.apodize ? ", apodized" : "");
}

}  // namespace

std::vector<std::string> write_noise_filter_figure(const ExperimentSpec& spec, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  TsvTable summary({"run", "lambda_t", "apodize", "fknee_hz", "sample_rate_hz", "f_defl_hz", "f_flat_hz",
                    "f_flat_over_f_defl", "label"});
  TsvTable rows({"run", "lag", "ninv_over_c0"});
  TsvTable psd({"run", "f_hz", "implied_inverse_psd", "exact_inverse_psd"});
  for (const RunSpec& run : spec.runs) {
    spdlog::info("run {}/{}: N⁻¹ filter of {}", run.index, spec.runs.size(), run.label);
    const sim::ScanSize size = scan_size(run.scan);
    const std::size_t n = size.samples / std::max<std::size_t>(size.intervals, 1);
    const double rate = run.scan.sample_rate_hz, t_samp = 1.0 / rate;
    const sim::NoiseParams np = noise_params(run, run.noise.fknee_list.front());
    const auto row = inverse_noise_row([&](double f) { return np.psd(f); }, rate, n,
                                       {static_cast<std::size_t>(run.solver.lambda_t), run.solver.apodize});
    const std::string id = std::to_string(run.index);
    for (std::size_t k = 1; k < row.size(); ++k) rows.add({id, std::to_string(k), fmt_double(row[k] / row[0])});

    // 400 frequencies, log-spaced from 1/(n t_samp) to Nyquist; f_flat is the
    // highest of them where S is off the exact spectrum by more than 2× either
    // way (0 if there is none). Below the knee the exact one falls like f², so
    // a flattened S lies above it.
    const double f_lo = rate / static_cast<double>(n), f_hi = rate / 2;
    double f_flat = 0;
    for (int i = 0; i < 400; ++i) {
      const double f = f_lo * std::pow(f_hi / f_lo, i / 399.0);
      const double s = implied_inverse_psd(row, f, t_samp), exact = t_samp / np.psd(f);
      psd.add({id, fmt_double(f), fmt_double(s), fmt_double(exact)});
      if (s > 2 * exact || s < 0.5 * exact) f_flat = f;
    }
    const double f_defl = 1.0 / (std::numbers::pi * run.solver.lambda_t * t_samp);
    summary.add({id, std::to_string(run.solver.lambda_t), run.solver.apodize ? "true" : "false",
                 fmt_double(np.fknee_hz), fmt_double(rate), fmt_double(f_defl), fmt_double(f_flat),
                 fmt_double(f_flat / f_defl), run.label});
  }
  std::vector<std::string> written{"noise_filter.tsv", "ninv_filter_rows.tsv", "ninv_filter_psd.tsv"};
  summary.write((d / written[0]).string());
  rows.write((d / written[1]).string());
  psd.write((d / written[2]).string());
  if (!spec.output.plots || !plots::gnuplot_available()) return written;

  // Left: implied against exact inverse spectrum; right: the rows (|c_k|/c_0).
  std::ostringstream s;
  s << "set encoding utf8\nset terminal pngcairo size 1400,560 font 'Sans,11'\nset output 'noise_filter.png'\n"
    << "set datafile separator '\\t'\nset multiplot layout 1,2\nset grid\nset logscale xy\nset format y '10^{%T}'\n"
    << "set key bottom right noenhanced\nset title 'Inverse noise spectrum implied by the band-limited row'\n"
    << "set xlabel 'f (Hz)'\nset format x '10^{%T}'\nset ylabel 't_{samp} / P(f)  (K^{-2})'\nplot "
    << "'ninv_filter_psd.tsv' skip 1 using 2:($1 == 1 ? $4 : NaN) with lines lw 3 lc rgb 'black' title 'exact'";
  for (const RunSpec& run : spec.runs)
    s << ", 'ninv_filter_psd.tsv' skip 1 using 2:($1 == " << run.index << " ? $3 : NaN) with lines lw 2 dt "
      << (run.solver.apodize ? 2 : 1) << " lc " << colour_of(spec, run) << " title " << plots::quote(run_title(run));
  s << "\nset title 'First row of N⁻¹ (diagonal left out)'\nset xlabel 'lag k (samples)'\n"
    << "set format x '10^{%T}'\nset ylabel '|N⁻¹_{0k}| / N⁻¹_{00}'\nplot ";
  for (const RunSpec& run : spec.runs)
    s << (run.index > 1 ? ", " : "") << "'ninv_filter_rows.tsv' skip 1 using 2:($1 == " << run.index
      << " ? abs($3) : NaN) with lines lw 2 dt " << (run.solver.apodize ? 2 : 1) << " lc " << colour_of(spec, run)
      << " title " << plots::quote(run_title(run));
  s << "\nunset multiplot\n";
  plots::run_gnuplot((d / "noise_filter.gp").string(), s.str());
  written.push_back("noise_filter.png");
  return written;
}

}  // namespace mm::exp
