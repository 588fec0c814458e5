#include "experiments/run/run_maps.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include "experiments/io/fault_injection.hpp"
#include "experiments/io/file_digest.hpp"
#include "experiments/io/fits_maps.hpp"
#include "experiments/io/output_files.hpp"
#include "experiments/run/map_products.hpp"
#include "plots/healpix_image.hpp"

namespace mm::exp {

namespace fs = std::filesystem;

namespace {

// output.maps with output.plots: PNGs of I for one solve, in μK, drawn by process 0:
// the input sky at the solved pixels, the solved map and their difference. The
// mean of the difference over the solved pixels is taken out of the last two,
// because 1/f noise leaves the I monopole almost unconstrained (as in
// map_err_i_uk, which is the RMS of the difference map drawn). The FITS file
// keeps the solution as solved. Files: <tag>_{input,map,residual}_i.png. solved_i: (12 nside²), NaN outside the solved
// pixels; input_i: (12 nside²), the pixelised input sky.
std::vector<std::string> draw_map_pngs(const fs::path& dir, const std::string& tag, const std::vector<double>& solved_i,
                                       const std::vector<double>& input_i, const std::string& label) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < solved_i.size(); ++s)
    if (std::isfinite(solved_i[s])) {
      sum += solved_i[s] - input_i[s];
      ++n;
    }
  const double offset = n > 0 ? sum / static_cast<double>(n) : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> in(solved_i.size(), nan), sol(solved_i.size(), nan), diff(solved_i.size(), nan);
  for (std::size_t s = 0; s < solved_i.size(); ++s)
    if (std::isfinite(solved_i[s])) {
      in[s] = 1e6 * input_i[s];
      sol[s] = 1e6 * (solved_i[s] - offset);
      diff[s] = sol[s] - in[s];
    }
  const std::vector<std::pair<std::string, std::string>> views{
      {"_input_i.png", "input sky I at the solved pixels (" + label + ")"},
      {"_map_i.png", "solved map I, mean offset removed (" + label + ")"},
      {"_residual_i.png", "solved − input I, mean removed (" + label + ")"}};
  const std::vector<const std::vector<double>*> maps{&in, &sol, &diff};  // 600 px wide: three per solve
  // Drawn in a temporary folder and renamed into dir, so dir never holds a
  // PNG cut short (a killed writer's folder is removed by the next one).
  const fs::path drawing = temporary_path((dir / "drawing").string());
  remove_output(drawing.string());
  if (const int injected = fault_point("mkdir", drawing.string()); injected != 0)
    fail_output("create the folder", drawing.string(), injected);
  std::error_code ec;
  fs::create_directory(drawing, ec);
  if (ec) fail_output("create the folder", drawing.string(), ec.value());
  std::vector<std::string> written;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const std::string png = tag + views[v].first;
    if (const int injected = fault_point("plot", (drawing / png).string()); injected != 0)
      fail_output("draw", (drawing / png).string(), injected);
    plots::render_healpix_map(*maps[v], (drawing / png).string(), {views[v].second, "μK", false, 600});
    rename_output((drawing / png).string(), (dir / png).string());
    written.push_back(png);
  }
  remove_output(drawing.string());
  return written;
}

}  // namespace

std::string write_run_map(const RunContext& cx, const RunSpec& run, const Problem& pb, std::span<const double> x,
                          std::span<const double> binned_b, const std::string& path, const std::string& tag,
                          const std::vector<double>& input_i, const std::string& label) {
  const bool writer = cx.comm.rank() == 0;
  const auto ns = static_cast<std::size_t>(pb.domain->n_stokes());
  MapProducts extras;
  ProductFile file{{.nside = run.scan.nside, .units = "K_CMB", .columns = ns}, {{x, ns}}};
  if (cx.spec.output.products) {
    extras = map_products(pb, binned_b);
    file = product_file(pb, x, extras, run.scan.nside);
  }
  if (writer) fs::create_directories(fs::path(path).parent_path());
  std::vector<double> map_i;  // the full-sky I, for the map plots only
  write_solved_pixels_fits(path, file.header, *pb.domain, file.sources, writer, cx.draw_maps ? &map_i : nullptr);
  if (!writer) return "";
  // Drawn beside the journal's map, copied with it under the run's number.
  if (cx.draw_maps) draw_map_pngs(fs::path(path).parent_path(), tag, map_i, input_i, label);
  return file_digest(path);
}

}  // namespace mm::exp
