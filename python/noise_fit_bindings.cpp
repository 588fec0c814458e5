// mapmaker.fit_noise: the noise model of sim/noise_fit.hpp fitted to each
// stationary interval of a TOD, returned in the form solve()'s noise= takes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "python/array_views.hpp"
#include "python/bindings.hpp"
#include "sim/noise_fit.hpp"

namespace mm::py_api {

namespace py = pybind11;

void bind_noise_fit(py::module_& m) {
  m.def(
      "fit_noise",
      [](py::object tod, py::object intervals, double sample_rate_hz, double fmax_hz, py::object flags) {
        const RealArray d = RealArray::from(tod, "tod");
        const IndexArray bounds = IndexArray::from(intervals, "intervals");
        if (d.shape().size() != 1) throw py::value_error("tod has shape " + shape_text(d.shape()) + ": expected (n)");
        if (bounds.shape().size() != 2 || bounds.shape()[1] != 2)
          throw py::value_error("intervals has shape " + shape_text(bounds.shape()) +
                                ": expected [n_intervals, 2] ([begin, end) per interval)");
        const std::size_t k = bounds.shape()[0];
        const auto b = bounds.values();
        const std::size_t n = d.values().size();
        std::vector<char> gap(n, 0);  // flagged samples: not noise (sim::fit_noise_with_gaps)
        if (!flags.is_none()) gap = flag_bytes(flags, n, "flags", "tod has " + std::to_string(n) + " samples");
        py::array_t<double> sigma2(static_cast<py::ssize_t>(k)), fknee(static_cast<py::ssize_t>(k)),
            alpha(static_cast<py::ssize_t>(k)), e_sigma2(static_cast<py::ssize_t>(k)),
            e_fknee(static_cast<py::ssize_t>(k)), e_alpha(static_cast<py::ssize_t>(k));
        for (std::size_t j = 0; j < k; ++j) {
          const int64_t begin = b[2 * j], end = b[2 * j + 1];
          if (begin < 0 || end < begin || static_cast<std::size_t>(end) > d.values().size())
            throw py::value_error("intervals: interval " + std::to_string(j) + " is [" + std::to_string(begin) + ", " +
                                  std::to_string(end) + "), outside the tod's " +
                                  std::to_string(d.values().size()) + " samples");
          sim::NoiseFit fit;
          try {
            const auto at = static_cast<std::size_t>(begin), len = static_cast<std::size_t>(end - begin);
            fit = sim::fit_noise_with_gaps(d.values().subspan(at, len), std::span<const char>(gap).subspan(at, len),
                                           sample_rate_hz, fmax_hz);
          } catch (const std::invalid_argument& e) {
            throw py::value_error("interval " + std::to_string(j) + ": " + e.what());
          }
          sigma2.mutable_at(j) = fit.params.sigma2_k2;
          fknee.mutable_at(j) = fit.params.fknee_hz;
          alpha.mutable_at(j) = fit.params.alpha;
          e_sigma2.mutable_at(j) = fit.sigma2_error;
          e_fknee.mutable_at(j) = fit.fknee_error;
          e_alpha.mutable_at(j) = fit.alpha_error;
        }
        py::dict noise, errors;
        noise["sigma2_k2"] = sigma2;
        noise["fknee_hz"] = fknee;
        noise["alpha"] = alpha;
        noise["sample_rate_hz"] = sample_rate_hz;
        errors["sigma2_k2"] = e_sigma2;
        errors["fknee_hz"] = e_fknee;
        errors["alpha"] = e_alpha;
        return py::make_tuple(noise, errors);
      },
      py::arg("tod"), py::arg("intervals"), py::kw_only(), py::arg("sample_rate_hz"), py::arg("fmax_hz") = 0.0,
      py::arg("flags") = py::none(),
      R"(Fits P(f) = sigma2 t_samp (1 + (f_knee / f)^alpha) to each interval's samples
(Whittle likelihood on the periodogram of the first differences; docs/python.md).
tod (n) float64, K (noise-dominated: fit the residual of a first map where the
sky is bright); intervals (K, 2) [begin, end); fmax_hz: highest frequency fitted
(0: Nyquist); flags (n) bool, True where a sample is not noise (a glitch,
a cut): filled by interpolation, sigma2 and f_knee scaled back for them.
Returns (noise, errors): noise is a dict that solve(noise=...)
takes, {sigma2_k2, fknee_hz, alpha: (K) arrays, sample_rate_hz}; errors holds
one standard deviation of each (K) array.)");
}

}  // namespace mm::py_api
