// mapmaker-report: reads the paper studies' results and writes
// docs/reproduction.md, one section per study with its plots and claims; with
// --regime, the regime map's results and docs/regime.md.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "mapmaker_commit.hpp"
#include "report/markdown.hpp"
#include "report/paper_regime_sections.hpp"
#include "report/paper_size_sections.hpp"
#include "report/regime_report.hpp"
#include "report/run_times.hpp"
#include "report/study_sections.hpp"

namespace {

const char* kUsage =
    "usage: mapmaker-report [--regime] [--results DIR] [--out FILE] [--figures DIR]\n"
    "\n"
    "Reads the results of the paper studies (experiments/paper/*.yaml, run by\n"
    "scripts/reproduce.sh, and the paper-size profile experiments/paper_size/*.yaml,\n"
    "run by scripts/reproduce.sh --paper-size) and writes a markdown report: for table 1 and\n"
    "figures 1 to 11, the plots and the paper's claims beside the values\n"
    "measured here, with a verdict and its reason. A study not yet run is\n"
    "listed as such.\n"
    "\n"
    "  --regime       the regime map instead (experiments/regime/*.yaml, run by\n"
    "                 scripts/reproduce.sh --regime): the gain of each two-level\n"
    "                 preconditioner over M_BD against samples per pixel crossing,\n"
    "                 the knee and the polariser, per scan (default out\n"
    "                 docs/regime.md, figures docs/figures/regime)\n"
    "  --results DIR  where the studies wrote (default results)\n"
    "  --out FILE     the report (default docs/reproduction.md)\n"
    "  --figures DIR  where its plots are copied (default docs/figures/reproduction)\n";

std::string machine() {
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const double gib = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE)) /
                     (1024.0 * 1024.0 * 1024.0);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%ld cores, %.0f GiB", cores, gib);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace mm::report;
  std::string results = "results", out, figures;
  bool regime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "mapmaker-report: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--regime") regime = true;
    else if (a == "--results") results = value();
    else if (a == "--out") out = value();
    else if (a == "--figures") figures = value();
    else {
      std::fprintf(stderr, "mapmaker-report: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (out.empty()) out = regime ? "docs/regime.md" : "docs/reproduction.md";
  if (figures.empty()) figures = regime ? "docs/figures/regime" : "docs/figures/reproduction";
  try {
    if (regime) {
      if (fs::path(out).has_parent_path()) fs::create_directories(fs::path(out).parent_path());
      RegimeReportContext ctx;
      ctx.command = "scripts/reproduce.sh --regime   # the three studies of experiments/regime/, then this report";
      ctx.commit = MAPMAKER_COMMIT;
      ctx.machine = machine();
      ctx.figures_dir = figures;
      fs::create_directories(figures);
      ctx.figures_rel = fs::relative(fs::absolute(figures), fs::absolute(out).parent_path()).string();
      ctx.run_times = run_times_markdown(results + "/reproduce/times.tsv", true);
      const std::string md = render_regime_report(results, ctx);
      std::ofstream f(out);
      f << md;
      if (!f) throw std::runtime_error(out + ": cannot write");
      std::printf("report: %s\n", out.c_str());
      return 0;
    }
    // Figures 3, 5 and 8–10 with the paper-size profile beside the scaled studies.
    Section fig3 = fig3_section(results), fig5 = fig5_section(results), fig8_9 = fig8_9_section(results),
            fig10 = fig10_section(results);
    add_fig3_paper_size(fig3, results);
    add_fig5_paper_size(fig5, results);
    add_fig8_9_paper_size(fig8_9, results);
    add_fig10_paper_size(fig10, results);
    // The method differences first (every verdict is taken with them), the
    // scan speed before the figures whose regime it fixes, the advice last.
    std::vector<Section> sections = {method_differences_section(),
                                     table1_section(results),
                                     fig1_section(results),
                                     fig2_section(results),
                                     scan_speed_section(results),
                                     fig3,
                                     fig4_section(results),
                                     fig5,
                                     fig6_section(results),
                                     fig7_section(results),
                                     fig8_9,
                                     fig10,
                                     fig11_section(results),
                                     which_preconditioner_section(results)};
    fs::create_directories(figures);
    if (fs::path(out).has_parent_path()) fs::create_directories(fs::path(out).parent_path());
    // Plots are copied under names that say their study: fig3_panels.png, fig2_run1_hits.png, …
    for (Section& s : sections)
      for (std::string& p : s.plots) {
        const fs::path src(p);
        std::string name = src.filename().string();
        const std::string study = src.parent_path().filename().string();
        if (name.rfind(study, 0) != 0) name = study + "_" + name;
        if (!fs::exists(src)) {
          std::fprintf(stderr, "mapmaker-report: warning: %s: plot missing\n", p.c_str());
          continue;
        }
        fs::copy_file(src, fs::path(figures) / name, fs::copy_options::overwrite_existing);
        p = name;
      }
    ReportContext ctx;
    ctx.command = "scripts/reproduce.sh                # the scaled profile, then the report\n    scripts/reproduce.sh --paper-size   # figures 3, 5 and 8–10 at the paper's size";
    ctx.commit = MAPMAKER_COMMIT;
    ctx.machine = machine();
    ctx.figures_rel = fs::relative(fs::absolute(figures), fs::absolute(out).parent_path()).string();
    ctx.run_times = run_times_markdown(results + "/reproduce/times.tsv");
    std::ofstream f(out);
    f << render_report(sections, ctx);
    if (!f) throw std::runtime_error(out + ": cannot write");
    std::printf("report: %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mapmaker-report: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
