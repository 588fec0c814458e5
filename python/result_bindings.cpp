#include "python/result_bindings.hpp"

#include <cmath>

#include "experiments/io/fits_maps.hpp"
#include "experiments/run/map_products.hpp"
#include "solver/pointing.hpp"

namespace mm::py_api {

namespace py = pybind11;

namespace {

py::array_t<double> vector_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

}  // namespace

std::vector<int64_t> hit_counts(std::span<const int64_t> pixels, int nside, const Communicator& comm) {
  const std::size_t npix = 12 * static_cast<std::size_t>(nside) * static_cast<std::size_t>(nside);
  std::vector<double> hits(npix, 0.0);  // doubles for the reduction: exact below 2⁵³ samples
  for (const int64_t p : pixels)
    if (p != kFlaggedPixel) hits[static_cast<std::size_t>(p)] += 1;  // a flagged sample hits nothing
  return summed_hits(std::move(hits), comm);
}

std::vector<int64_t> summed_hits(std::vector<double> local, const Communicator& comm) {
  comm.allreduce_sum(local);
  return {local.begin(), local.end()};
}

Result make_result(const SolveOutcome& o, const exp::Problem& pb, int nside, const std::vector<int64_t>& hits,
                   std::span<const double> binned_b, std::size_t samples, std::size_t intervals, double assemble_s) {
  Result r;
  const SolveResult& res = o.result;
  const int ns = pb.domain->n_stokes();
  exp::ProductColumns columns;
  {
    py::gil_scoped_release release;
    columns = exp::product_columns(pb, res.x, exp::map_products(pb, binned_b), nside);  // collective
  }
  const auto npix = static_cast<py::ssize_t>(12) * nside * nside;
  // Columns [first, first + count) as one array: (count, npix), or (npix) for one.
  auto stacked = [&](std::size_t first, std::size_t count) {
    py::array_t<double> a = count > 1 ? py::array_t<double>({static_cast<py::ssize_t>(count), npix})
                                      : py::array_t<double>(npix);
    double* out = a.mutable_data();
    for (std::size_t k = 0; k < count; ++k) {
      const std::vector<double>& m = columns.maps[first + k];
      for (std::size_t s = 0; s < m.size(); ++s) out[k * m.size() + s] = std::isfinite(m[s]) ? m[s] : kUnseen;
    }
    return a;
  };
  // product_columns' order: the map, HITS, RCOND, the covariance, the binned map.
  const auto n = static_cast<std::size_t>(ns), width = ns == 3 ? std::size_t{6} : std::size_t{1};
  r.map = stacked(0, n);
  r.rcond = stacked(n + 1, 1);
  r.cov = stacked(n + 2, width);
  r.binned = stacked(n + 2 + width, n);
  py::array_t<int64_t> h(npix);
  std::copy(hits.begin(), hits.end(), h.mutable_data());
  r.hits = h;
  r.nside = nside;
  r.stokes = ns == 3 ? "IQU" : "I";
  r.iterations = res.iterations;
  r.converged = res.converged();
  r.reason = to_string(res.reason);
  r.detail = res.detail;
  r.residuals = vector_array(res.rel_residual);
  r.true_residual = res.true_rel_residual;
  r.coarse_drift = vector_array(res.invariant_drift);
  r.restorations = res.restorations;
  r.preconditioner = o.preconditioner;
  r.coarse_space = o.coarse_space;
  r.variant = o.variant;
  r.fallback = o.fallback;
  r.dim_z = o.dim_z;
  r.ritz_values = vector_array(o.ritz_values);
  r.ritz_residuals = vector_array(o.ritz_residuals);
  r.solved_pixels = pb.domain->n_global_pixels();
  r.observed_pixels = pb.observed_pixels;
  r.excluded_pixels = pb.excluded_pixels;
  r.samples = samples;
  r.intervals = intervals;
  py::dict t;
  t["assemble_s"] = assemble_s;
  t["coarse_setup_s"] = o.coarse_setup_s;
  t["prior_s"] = o.prior_s;
  t["ritz_s"] = o.ritz_s;
  t["az_s"] = o.az_s;
  t["factor_s"] = o.factor_s;
  t["correction_s"] = o.correction_s;
  t["setup_a_products"] = o.setup_a_products;
  t["solve_s"] = o.solve_s;
  t["iter_s"] = o.iter_s;
  t["depoint_ms"] = o.depoint_ms;
  t["noise_ms"] = o.noise_ms;
  t["point_ms"] = o.point_ms;
  t["reduce_ms"] = o.reduce_ms;
  t["precond_ms"] = o.precond_ms;
  r.timings = t;
  return r;
}

void bind_result(py::module_& m) {
  py::class_<Result>(m, "Result", "The outcome of one solve (docs/python.md, \"The result\").")
      .def_readonly("map", &Result::map,
                    "(3, 12 nside²) I, Q, U or (12 nside²) I, K_CMB; UNSEEN outside the solved pixels")
      .def_readonly("hits", &Result::hits, "(12 nside²) int64 samples per pixel")
      .def_readonly("rcond", &Result::rcond,
                    "(12 nside²) reciprocal condition number of each solved pixel's I, Q, U block; UNSEEN elsewhere")
      .def_readonly("cov", &Result::cov,
                    "(6, 12 nside²) II IQ IU QQ QU UU of the white-noise covariance (P^T diag(N^-1) P)^-1, K^2 "
                    "((12 nside²) for I); UNSEEN outside the solved pixels")
      .def_readonly("binned", &Result::binned,
                    "as map: the binned map (P^T diag(N^-1) P)^-1 P^T diag(N^-1) d, K_CMB; UNSEEN outside the solved "
                    "pixels")
      .def_readonly("nside", &Result::nside)
      .def_readonly("stokes", &Result::stokes, "IQU or I")
      .def_readonly("iterations", &Result::iterations)
      .def_readonly("converged", &Result::converged)
      .def_readonly("reason", &Result::reason, "converged | max_iterations | breakdown | stagnation")
      .def_readonly("detail", &Result::detail)
      .def_readonly("residuals", &Result::residuals, "(iterations + 1) ‖r_i‖/‖b‖, as history.tsv")
      .def_readonly("true_residual", &Result::true_residual, "‖b − A x‖/‖b‖ recomputed at the end")
      .def_readonly("coarse_drift", &Result::coarse_drift,
                    "(iterations + 1) ‖Qᵀr_i‖/‖r_i‖ held below 1e-8 by A-DEF2's deflation guard, as history.tsv; "
                    "empty without it")
      .def_readonly("restorations", &Result::restorations, "restorations of Zᵀ r = 0 (one A-product each)")
      .def_readonly("preconditioner", &Result::preconditioner)
      .def_readonly("coarse_space", &Result::coarse_space)
      .def_readonly("variant", &Result::variant)
      .def_readonly("fallback", &Result::fallback)
      .def_readonly("dim_z", &Result::dim_z)
      .def_readonly("ritz_values", &Result::ritz_values)
      .def_readonly("ritz_residuals", &Result::ritz_residuals)
      .def_readonly("solved_pixels", &Result::solved_pixels)
      .def_readonly("observed_pixels", &Result::observed_pixels)
      .def_readonly("excluded_pixels", &Result::excluded_pixels)
      .def_readonly("samples", &Result::samples)
      .def_readonly("intervals", &Result::intervals)
      .def_readonly("timings", &Result::timings)
      .def("__repr__", [](const Result& r) {
        return "<mapmaker.Result " + r.stokes + " nside " + std::to_string(r.nside) + ", " + r.preconditioner +
               (r.dim_z > 0 ? " (" + r.coarse_space + ", dim Z " + std::to_string(r.dim_z) + ")" : "") + ": " +
               r.reason + " after " + std::to_string(r.iterations) + " iterations, " + std::to_string(r.solved_pixels) +
               " pixels>";
      });
}

}  // namespace mm::py_api
