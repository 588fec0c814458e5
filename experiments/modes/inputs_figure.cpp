#include "experiments/modes/inputs_figure.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "experiments/io/fits_maps.hpp"
#include "experiments/io/tsv_table.hpp"
#include "experiments/run/make_scan.hpp"
#include "experiments/run/simulated_share.hpp"
#include "plots/gnuplot.hpp"
#include "plots/healpix_image.hpp"
#include "sim/cmb_sky.hpp"
#include "sim/noise.hpp"
#include "solver/inverse_noise.hpp"

namespace mm::exp {

std::vector<std::string> write_inputs_figure(const ExperimentSpec& spec, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  std::vector<std::string> written;
  TsvTable rows({"row", "lag", "ninv_over_c0"});
  std::vector<std::pair<int, std::string>> legend;
  const bool plots = spec.output.plots && plots::gnuplot_available();
  for (const RunSpec& run : spec.runs) {
    spdlog::info("run {}/{}: inputs of {}", run.index, spec.runs.size(), run.label);
    const std::string tag = "run" + std::to_string(run.index);
    const sim::Scan scan = make_scan(run.scan);
    std::vector<double> hits(12 * static_cast<std::size_t>(run.scan.nside) * run.scan.nside, 0.0);
    for (int64_t p : scan.pixels) hits[static_cast<std::size_t>(p)] += 1;
    for (double& h : hits)
      if (h == 0) h = std::numeric_limits<double>::quiet_NaN();
    write_healpix_fits((d / (tag + "_hits.fits")).string(), {.maps = {&hits}, .units = "samples"});
    written.push_back(tag + "_hits.fits");
    if (plots) {
      plots::render_healpix_map(hits, (d / (tag + "_hits.png")).string(),
                                {"hits: " + run.scan.type + " (" + run.label + ")", "samples per pixel", true, 800});
      written.push_back(tag + "_hits.png");
    }

    // First run: the first row of N⁻¹ (its first interval's length) for each
    // knee frequency listed in noise.fknee_hz, relative to the diagonal.
    if (run.index == 1)
      for (std::size_t f = 0; f < run.noise.fknee_list.size(); ++f) {
        const sim::NoiseParams np = noise_params(run, run.noise.fknee_list[f]);
        const auto row = inverse_noise_row([&](double x) { return np.psd(x); }, np.sample_rate_hz,
                                           scan.interval_begin[1] - scan.interval_begin[0],
                                           {static_cast<std::size_t>(run.solver.lambda_t), run.solver.apodize});
        const int id = static_cast<int>(f) + 1;
        for (std::size_t k = 1; k < row.size(); ++k)
          rows.add({std::to_string(id), std::to_string(k), fmt_double(row[k] / row[0])});
        legend.emplace_back(id, "f_knee = " + fmt_double(np.fknee_hz) + " Hz");
      }

    if (run.index == 1 && run.sky.enabled) {
      const auto sky = sim::simulate_cmb({run.sky.cl_file, run.sky.nside, run.sky.lmax, run.sky.fwhm_arcmin, run.sky.seed});
      write_healpix_fits((d / "sky.fits").string(), {.maps = {&sky.i, &sky.q, &sky.u}, .units = "K_CMB"});
      written.push_back("sky.fits");
      if (plots) {
        std::vector<double> uk(sky.i);
        for (double& v : uk) v *= 1e6;
        plots::render_healpix_map(uk, (d / "sky_i.png").string(),
                                  {"CMB temperature, nside " + std::to_string(sky.nside), "μK", false, 800});
        written.push_back("sky_i.png");
      }
    }
  }
  rows.write((d / "ninv_rows.tsv").string());
  written.push_back("ninv_rows.tsv");
  if (plots) {
    std::ostringstream s;
    s << "set encoding utf8\nset terminal pngcairo size 900,600 font 'Sans,11'\nset output 'ninv_rows.png'\n"
      << "set title 'First row of N⁻¹ (diagonal left out)'\nset xlabel 'lag k (samples)'\n"
      << "set ylabel '|N⁻¹_{0k}| / N⁻¹_{00}'\nset logscale xy\nset format y '10^{%T}'\nset grid\n"
      << "set key top right noenhanced\nset datafile separator '\\t'\nplot ";
    for (std::size_t k = 0; k < legend.size(); ++k)
      s << (k ? ", " : "") << "'ninv_rows.tsv' skip 1 using 2:($1 == " << legend[k].first
        << " ? abs($3) : NaN) with lines lw 2 title " << plots::quote(legend[k].second);
    s << "\n";
    plots::run_gnuplot((d / "ninv_rows.gp").string(), s.str());
    written.push_back("ninv_rows.png");
  }
  return written;
}

}  // namespace mm::exp
