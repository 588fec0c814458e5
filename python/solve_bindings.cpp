// The pybind11 definitions of solve(), mapmaker.Solver and solve_export():
// numpy arrays (or an export directory) in, mapmaker.Result out
// (array_solver.hpp, export_solve.hpp).
#include <pybind11/pybind11.h>

#include <string>

#include "python/array_solver.hpp"
#include "python/bindings.hpp"
#include "python/export_solve.hpp"

namespace mm::py_api {

namespace py = pybind11;

namespace {

// nside is taken as any object and checked here: pybind11's own refusal of
// a missing or float nside ("incompatible function arguments") dumped the
// arrays and named no argument.
int checked_nside(const py::object& nside, const std::string& caller) {
  if (nside.is_none()) throw py::type_error(caller + ": nside is missing: the HEALPix nside of pixels (RING)");
  if (!py::isinstance<py::int_>(nside) || py::isinstance<py::bool_>(nside))
    throw py::type_error(caller + ": nside: expected an integer, got " + py::repr(nside).cast<std::string>() + " (" +
                         py::str(nside.get_type().attr("__name__")).cast<std::string>() + ")");
  // Its value is checked with the arrays ("nside = 33: must be a power of two"); one past an int is out of range.
  const long long v = nside.cast<long long>();
  if (v < 1 || v > 8192) throw py::value_error(caller + ": nside = " + std::to_string(v) + ": must be a power of two up to 8192");
  return static_cast<int>(v);
}

// "RING" or "NEST": NEST indices were taken as RING without a word.
bool is_nest(const std::string& ordering, const std::string& caller) {
  if (ordering != "RING" && ordering != "NEST")
    throw py::value_error(caller + ": ordering: expected \"RING\" or \"NEST\", got \"" + ordering + "\"");
  return ordering == "NEST";
}

ArrayArguments arguments(py::object pixels, py::object intervals, const py::object& nside, py::object psi,
                         py::object weights, py::object ninv_rows, py::object noise, py::object flags,
                         const std::string& ordering, const std::string& caller) {
  return {std::move(pixels),    std::move(intervals), std::move(psi),
          std::move(weights),   std::move(ninv_rows), std::move(noise),
          std::move(flags),     checked_nside(nside, caller), is_nest(ordering, caller)};
}

}  // namespace

void bind_solve(py::module_& m) {
  py::class_<ArraySolver>(m, "Solver", R"(A map-making problem's operators (P, N⁻¹, A, M_BD) and preconditioner,
kept for one right-hand side after another: the coarse space is built once and
carries over (the Monte-Carlo reuse). Arguments as for solve(), without tod.)")
      .def(py::init([](py::object pixels, py::object intervals, py::object nside, py::object psi, py::object weights,
                       py::object ninv_rows, py::object noise, py::object flags, py::object prior_tod,
                       py::object comm, const std::string& ordering, py::kwargs options) {
             auto s = std::make_unique<ArraySolver>(
                 arguments(pixels, intervals, nside, psi, weights, ninv_rows, noise, flags, ordering, "Solver()"),
                 py::none(),
                 prior_tod, std::move(comm), py::dict(options), "Solver()");
             s->warn_if_many_excluded();
             return s;
           }),
           py::arg("pixels"), py::arg("intervals"), py::kw_only(), py::arg("nside") = py::none(),
           py::arg("psi") = py::none(),
           py::arg("weights") = py::none(), py::arg("ninv_rows") = py::none(), py::arg("noise") = py::none(),
           py::arg("flags") = py::none(), py::arg("prior_tod") = py::none(), py::arg("comm") = py::none(),
           py::arg("ordering") = "RING")
      .def("solve", &ArraySolver::solve, py::arg("tod"), py::kw_only(), py::arg("progress") = py::none(),
           "Solves for the TOD of this process's samples: a mapmaker.Result.")
      .def_property_readonly("dim_z", &ArraySolver::dim_z, "dimension of the coarse space the next solve uses")
      .def_property_readonly("solved_pixels", &ArraySolver::solved_pixels)
      .def_property_readonly("excluded_pixels", &ArraySolver::excluded_pixels)
      .def_property_readonly("nside", &ArraySolver::nside);

  m.def(
      "solve",
      [](py::object pixels, py::object tod, py::object intervals, py::object nside, py::object psi, py::object weights,
         py::object ninv_rows, py::object noise, py::object flags, py::object prior_tod, py::object comm,
         py::object progress, const std::string& ordering, py::kwargs options) {
        if (tod.is_none()) throw py::type_error("tod: expected an array, got None");
        // One right-hand side: an a posteriori space needs its previous system given.
        const std::string space = options.contains("coarse_space") ? py::str(options["coarse_space"]) : py::str("");
        if ((space == "a_posteriori" || space == "a_posteriori_cg") && prior_tod.is_none())
          throw py::value_error("solve(): coarse_space = \"" + space +
                                "\" needs prior_tod, a noise-only TOD of the "
                                "same samples (or use mapmaker.Solver, whose first solve yields Z_D for the next)");
        ArraySolver s(arguments(pixels, intervals, nside, psi, weights, ninv_rows, noise, flags, ordering, "solve()"),
                      tod,
                      prior_tod, std::move(comm), py::dict(options), "solve()");
        s.warn_if_many_excluded();
        return s.solve_first(progress);
      },
      py::arg("pixels"), py::arg("tod"), py::arg("intervals"), py::kw_only(), py::arg("nside") = py::none(),
      py::arg("psi") = py::none(), py::arg("weights") = py::none(), py::arg("ninv_rows") = py::none(),
      py::arg("noise") = py::none(), py::arg("flags") = py::none(), py::arg("prior_tod") = py::none(),
      py::arg("comm") = py::none(), py::arg("progress") = py::none(), py::arg("ordering") = "RING",
      R"(Solves A x = b, A = Pᵀ N⁻¹ P, b = Pᵀ N⁻¹ tod, with PCG (docs/python.md).

pixels (n) int64 HEALPix indices at nside, RING (or NEST with ordering="NEST";
the map is RING either way); tod (n) float64, K_CMB;
intervals (K, 2) [begin, end) stationary intervals tiling the n samples;
psi (n) polariser angles in rad, or weights (n, 3) = 1, cos 2psi, sin 2psi
(neither: intensity only); ninv_rows (K, lambda_t + 1) N⁻¹ first rows, or
noise = {sigma2_k2, fknee_hz, sample_rate_hz} per interval (scalars or (K)),
built with lambda_t and apodize; flags (n) bool (or integer, nonzero = flagged):
samples that take no part in the solution, as a pixel of -1 does (their tod
values must still be finite); prior_tod: a noise-only TOD for the a
posteriori coarse spaces; comm: an mpi4py communicator, each process passing
its own intervals; progress: a callable(iteration, rel_residual) called after
each iteration (Ctrl-C stops a solve on one process). Other keywords: the solver keys of docs/experiments.md
(preconditioner, coarse_space, tolerance, max_iterations, ...).)");

  m.def(
      "solve_export",
      [](const std::string& dir, py::object comm, py::object progress, py::kwargs options) {
        return solve_export(dir, std::move(comm), py::dict(options), progress);
      },
      py::arg("path"), py::kw_only(), py::arg("comm") = py::none(), py::arg("progress") = py::none(),
      R"(Solves an export directory (docs/data_format.md) as `mapmaker run` does with input: {dir: path}.
Keywords: the solver keys of docs/experiments.md; comm: an mpi4py communicator
(each process reads its share of the intervals); progress: as for solve().)");
}

}  // namespace mm::py_api
