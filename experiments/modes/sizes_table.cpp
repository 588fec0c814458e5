#include "experiments/modes/sizes_table.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <unordered_set>
#include <vector>

#include "experiments/io/tsv_table.hpp"
#include "experiments/run/memory_estimate.hpp"
#include "experiments/spec/parse_spec.hpp"
#include "sim/circle_scan.hpp"
#include "sim/grid_scan.hpp"

namespace mm::exp {

namespace {

// The paper's table 1 (Szydlarski et al. 2014): pixels and time samples per case.
struct PaperSize {
  const char* pixels;
  const char* samples;
};
PaperSize paper_size(const std::string& c) {
  if (c == "1") return {"7762", "1.0e6"};
  if (c == "2") return {"20585", "2.0e6"};
  if (c == "3") return {"998836", "2.0e9"};
  return {"-", "-"};
}

std::size_t observed_pixels(const ScanSpec& s) {
  if (s.type != "grid") {
    std::vector<sim::Detector> detectors;
    for (const DetectorSpec& d : s.detectors) detectors.push_back(d.pointing);
    return sim::count_observed_pixels(s.circles, detectors);
  }
  std::unordered_set<int64_t> seen;
  for (const DetectorSpec& d : s.detectors) {
    const sim::Scan scan = sim::grid_scan(s.grid, sim::Polariser::fast, d.pointing);  // ≈ 1e6 samples: small
    seen.insert(scan.pixels.begin(), scan.pixels.end());
  }
  return seen.size();
}

}  // namespace

std::string write_sizes_table(const ExperimentSpec& spec, const std::string& dir) {
  TsvTable t({"run", "case", "scan", "polariser", "nside", "intervals", "pixels", "samples", "paper_pixels",
              "paper_samples", "pixels_over_paper"});
  for (const RunSpec& run : spec.runs) {
    const auto size = scan_size(run.scan);
    spdlog::info("run {}/{}: counting the pixels of {} ({} samples)", run.index, spec.runs.size(), run.label,
                 size.samples);
    const std::size_t pixels = observed_pixels(run.scan);
    const std::string c = case_of(run.scan.type);
    const PaperSize paper = paper_size(c);
    const std::string ratio = paper.pixels[0] == '-' ? "-" : fmt_double(static_cast<double>(pixels) / std::stod(paper.pixels));
    t.add({std::to_string(run.index), c, run.scan.type, sim::to_string(run.scan.polariser), std::to_string(run.scan.nside),
           std::to_string(size.intervals), std::to_string(pixels), std::to_string(size.samples), paper.pixels,
           paper.samples, ratio});
  }
  const std::string path = (std::filesystem::path(dir) / "table1.tsv").string();
  t.write(path);
  return path;
}

}  // namespace mm::exp
