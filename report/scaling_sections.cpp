// Figures 8 to 10: time to solution, speed-ups over M_BD and the time per
// iteration against the number of MPI processes (scripts/scaling.sh).
#include <algorithm>
#include <cmath>
#include <map>

#include "report/runs.hpp"
#include "report/study_sections.hpp"

namespace mm::report {
namespace {

struct Scaling {
  std::string name;  // strong | weak
  std::vector<Run> runs;
};

std::vector<Scaling> read_scaling(const std::string& results) {
  std::vector<Scaling> out;
  for (const std::string name : {"strong", "weak"}) {
    const std::string path = results + "/scaling_fig8_" + name + "/scaling.tsv";
    out.push_back({name, read_runs(path)});
  }
  return out;
}


const char* kScalingConfig =
    "Big circles scaled as in figure 3 (nside 128, 4 × 2048 samples a circle, fast polariser, λ_T = 512, f_knee "
    "0.5 / 1 Hz), "
    "1 and 2 processes on this 2-core machine (`scripts/scaling.sh … \"1 2\"`; a cluster takes more counts and "
    "`--mpirun`). Strong: 128 circles; weak: 64 circles per process. Paper: up to 2048 processes × 6 threads on "
    "Hopper.";

}  // namespace

Section fig8_9_section(const std::string& results) {
  Section s;
  s.heading = "Figures 8 and 9";
  s.what = "Total time in the solver and the speed-up of the two-level preconditioners over M_BD against the "
           "number of MPI processes, strong and weak scaling, with the set-up (preconditioner and coarse "
           "space) counted separately.";
  s.experiment = "`experiments/paper/fig8_strong.yaml`, `experiments/paper/fig8_weak.yaml` through "
                 "`scripts/scaling.sh`";
  s.configuration = kScalingConfig;
  try {
    std::vector<std::vector<std::string>> rows;
    double best_post = kNaN, best_pri = kNaN, best_post_setup = kNaN, best_pri_setup = kNaN;
    double iter_gain_hi = 0, per_iter_lo = 1e300;
    for (const Scaling& sc : read_scaling(results)) {
      for (auto& [np, by] : by_processes(sc.runs)) {
        if (!by.count("bd")) continue;
        const Run& bd = by["bd"];
        auto speed = [&](const std::string& k, bool setup) {
          if (!by.count(k)) return kNaN;
          const Run& r = by[k];
          return setup ? (bd.solve_s + bd.setup_s) / (r.solve_s + r.setup_s) : bd.solve_s / r.solve_s;
        };
        auto upd = [](double& b, double v) { b = std::isnan(b) ? v : std::max(b, v); };
        upd(best_post, speed("a_posteriori", false));
        upd(best_pri, speed("a_priori", false));
        upd(best_post_setup, speed("a_posteriori", true));
        upd(best_pri_setup, speed("a_priori", true));
        // The speed-up is (iteration gain) × (M_BD's time per iteration / the other's): keep both for the reason.
        for (const std::string k : {"a_priori", "a_posteriori"})
          if (by.count(k)) {
            iter_gain_hi = std::max(iter_gain_hi, gain(bd, by[k]));
            per_iter_lo = std::min(per_iter_lo, bd.iter_s / by[k].iter_s);
          }
        rows.push_back({sc.name, std::to_string(np),
                        std::to_string(bd.iterations) + " / " +
                            (by.count("a_priori") ? std::to_string(by["a_priori"].iterations) : "–") + " / " +
                            (by.count("a_posteriori") ? std::to_string(by["a_posteriori"].iterations) : "–"),
                        fixed(bd.solve_s, 2),
                        by.count("a_priori") ? fixed(by["a_priori"].solve_s, 2) : "–",
                        by.count("a_posteriori") ? fixed(by["a_posteriori"].solve_s, 2) : "–",
                        ratio(speed("a_priori", false)), ratio(speed("a_posteriori", false)),
                        ratio(speed("a_priori", true)), ratio(speed("a_posteriori", true))});
      }
      s.plots.push_back(results + "/scaling_fig8_" + sc.name + "/scaling_time.png");
    }
    s.tables.push_back(md_table({"scaling", "processes", "iterations M_BD / a priori / a posteriori", "M_BD solve (s)", "a priori solve (s)",
                                 "a posteriori solve (s)", "speed-up a priori", "speed-up a posteriori",
                                 "with set-up, a priori", "with set-up, a posteriori"},
                                rows));
    const std::string why =
        "speed-up = iteration gain × (M_BD's time per iteration / the two-level one's): here the iteration gain "
        "is at most " + ratio(iter_gain_hi) + " (this scaled case 3 has no plateau to remove, figure 3) while a "
        "two-level iteration costs up to " + ratio(1 / per_iter_lo) + " an M_BD one (figure 10), and the "
        "a posteriori set-up is a whole prior solve. " + std::string(kSetupRule);
    Claim a{"a posteriori: ~2.5× faster than M_BD (up to 3.5–4×)", "up to " + ratio(best_post),
            factor_verdict(best_post, 2.5), ""};
    Claim b{"a priori: ~1.5× faster than M_BD", "up to " + ratio(best_pri), factor_verdict(best_pri, 1.5), ""};
    Claim c{"with the set-up counted: a posteriori ~2×, a priori > 1×",
            "a posteriori up to " + ratio(best_post_setup) + ", a priori up to " + ratio(best_pri_setup),
            setup_verdict(best_post_setup, best_pri_setup), ""};
    for (Claim* x : {&a, &b, &c})
      if (x->verdict != Verdict::reproduced) x->reason = why;
    s.claims = {a, b, c};
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

Section fig10_section(const std::string& results) {
  Section s;
  s.heading = "Figure 10";
  s.what = "Time per iteration and its breakdown (de-pointing, N⁻¹ FFTs, pointing, the pixel reduction, the "
           "preconditioner) against the number of MPI processes.";
  s.experiment = "as figures 8 and 9";
  s.configuration = kScalingConfig;
  try {
    std::vector<std::vector<std::string>> rows;
    double worst = 0;
    for (const Scaling& sc : read_scaling(results)) {
      for (auto& [np, by] : by_processes(sc.runs)) {
        for (const std::string k : {"bd", "a_priori", "a_posteriori"}) {
          if (!by.count(k)) continue;
          const Run& r = by[k];
          if (by.count("bd")) worst = std::max(worst, r.iter_s / by["bd"].iter_s);
          rows.push_back({sc.name, std::to_string(np), r.kind_title(), fixed(1e3 * r.iter_s, 2),
                          fixed(r.depoint_ms, 2), fixed(r.noise_ms, 2), fixed(r.point_ms, 2), fixed(r.reduce_ms, 3),
                          fixed(r.precond_ms, 2)});
        }
      }
      s.plots.push_back(results + "/scaling_fig8_" + sc.name + "/scaling_breakdown.png");
    }
    s.tables.push_back(md_table({"scaling", "processes", "M", "ms / iteration", "de-point", "N⁻¹", "point",
                                 "reduce", "preconditioner"},
                                rows));
    Claim c{"the time per iteration is nearly the same for all preconditioners",
            "two-level time per iteration at most " + ratio(worst) + " M_BD's",
            worst <= 1.3 ? Verdict::reproduced : (worst <= 2 ? Verdict::partly : Verdict::not_reproduced), ""};
    if (c.verdict != Verdict::reproduced)
      c.reason = "an application of the two-level M costs a few n × dim Z products in pixel space (dim Z = 128 "
                 "a priori here, one column per interval), and with 8192 samples per interval the pixel domain is "
                 "large against the samples, so they are not small against A·x (the preconditioner column); the "
                 "paper's intervals are 1e6 samples";
    s.claims = {c};
  } catch (const std::exception& e) {
    s.missing = e.what();
  }
  return s;
}

}  // namespace mm::report
