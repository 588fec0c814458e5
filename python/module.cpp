// The Python module `mapmaker` (docs/python.md): the suite's libraries on
// numpy arrays and mpi4py communicators. Each part is bound by its own file
// (bindings.hpp); this one names the module, its errors and its logger.
#include <healpix_cxx/error_handling.h>
#include <pybind11/pybind11.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "experiments/io/npy_file.hpp"
#include "experiments/run/memory_guard.hpp"
#include "experiments/run/validate_problem.hpp"
#include "experiments/spec/spec_error.hpp"
#include "python/bindings.hpp"
#include "python/result_bindings.hpp"

#ifndef MAPMAKER_VERSION
#define MAPMAKER_VERSION "0.1.0"
#endif

namespace mm::py_api {

namespace py = pybind11;

void bind_errors(py::module_& m) {
  // The CLI's error classes, as Python exceptions with the CLI's messages:
  // bad data (NaN, pixels outside the map, short intervals …) and bad
  // options or experiment files are ValueErrors; a run too large for the
  // memory is a MemoryError.
  static py::exception<exp::DataError> data_error(m, "DataError", PyExc_ValueError);
  static py::exception<exp::SpecError> spec_error(m, "SpecError", PyExc_ValueError);
  static py::exception<exp::ResourceError> resource_error(m, "ResourceError", PyExc_MemoryError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const exp::DataError& e) {
      data_error(e.what());
    } catch (const exp::SpecError& e) {
      spec_error(e.what());
    } catch (const exp::ResourceError& e) {
      resource_error(e.what());
    } catch (const exp::NpyError& e) {
      data_error(e.what());
    } catch (const PlanckError& e) {  // HEALPix's own, not a std::exception
      PyErr_SetString(PyExc_RuntimeError, (std::string("HEALPix: ") + e.what()).c_str());
    }
  });
}

}  // namespace mm::py_api

PYBIND11_MODULE(mapmaker, m) {
  m.doc() = "CMB map-making with two-level preconditioners: A x = b, A = Pᵀ N⁻¹ P, by PCG (docs/python.md)";
  m.attr("__version__") = MAPMAKER_VERSION;
  m.attr("UNSEEN") = mm::py_api::kUnseen;
  // The CLI's log format, on stderr; set_log_level() changes its level.
  if (!spdlog::get("mapmaker")) spdlog::set_default_logger(spdlog::stderr_color_mt("mapmaker"));
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  mm::py_api::bind_errors(m);
  mm::py_api::bind_result(m);
  mm::py_api::bind_solve(m);
  mm::py_api::bind_experiments(m);
  mm::py_api::bind_noise_fit(m);
}
