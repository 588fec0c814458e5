#include "python/array_problem.hpp"

#include <array>
#include <optional>

#include "experiments/run/all_or_none.hpp"
#include "experiments/run/time_domain_arrays.hpp"
#include "sim/noise.hpp"
#include "solver/inverse_noise.hpp"
#include "solver/pointing.hpp"

namespace mm::py_api {

namespace py = pybind11;

namespace {

// One PSD parameter for each of k intervals: a scalar for all, or (k) values.
std::vector<double> per_interval(const py::dict& noise, const char* key, std::size_t k) {
  const std::string name = std::string("noise[\"") + key + "\"]";
  if (!noise.contains(key)) throw py::value_error("noise: missing " + std::string(key));
  const py::handle v = noise[key];
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return std::vector<double>(k, v.cast<double>());
  const RealArray a = RealArray::from(v, name);
  if (a.shape().empty()) return std::vector<double>(k, a.values()[0]);
  expect_shape(name, a.shape(), {k}, "one value per interval, or a scalar");
  return {a.values().begin(), a.values().end()};
}

// The N⁻¹ rows of 1/f + white noise, P(f) = σ² t_samp (f^α + f_knee^α) /
// (f^α + f_min^α) (sim/noise.hpp), built as a simulation's are
// (experiments/run/problem.cpp, inverse_noise_rows).
std::vector<std::vector<double>> psd_rows(const py::handle& noise_obj, std::span<const std::size_t> begin,
                                          const exp::SolverSpec& spec) {
  if (!py::isinstance<py::dict>(noise_obj))
    throw py::type_error("noise: expected a dict {sigma2_k2, fknee_hz, sample_rate_hz[, alpha, fmin_hz]}, got " +
                         py::repr(py::type::of(noise_obj)).cast<std::string>());
  const auto noise = py::reinterpret_borrow<py::dict>(noise_obj);
  for (const auto& [key, value] : noise) {
    const auto k = py::str(key).cast<std::string>();
    if (k != "sigma2_k2" && k != "fknee_hz" && k != "sample_rate_hz" && k != "alpha" && k != "fmin_hz")
      throw py::value_error("noise: unknown key " + k + " (expected sigma2_k2, fknee_hz, sample_rate_hz, alpha, fmin_hz)");
  }
  const std::size_t k = begin.size() - 1;
  const auto sigma2 = per_interval(noise, "sigma2_k2", k), fknee = per_interval(noise, "fknee_hz", k);
  // The slope and floor default to the paper's eq. 13: α = 2, no floor.
  auto optional = [&](const char* key, double fallback) {
    if (!noise.contains(key)) return std::vector<double>(k, fallback);
    return per_interval(noise, key, k);
  };
  const auto alpha = optional("alpha", 2.0), fmin = optional("fmin_hz", 0.0);
  if (!noise.contains("sample_rate_hz")) throw py::value_error("noise: missing sample_rate_hz");
  const double rate = noise["sample_rate_hz"].cast<double>();
  if (!(rate > 0)) throw py::value_error("noise: sample_rate_hz = " + std::to_string(rate) + ": must be > 0");
  const InverseNoiseRowOptions opt{static_cast<std::size_t>(spec.lambda_t), spec.apodize};
  std::vector<std::vector<double>> rows;
  for (std::size_t j = 0; j < k; ++j) {
    if (!(sigma2[j] > 0) || !(fknee[j] >= 0))
      throw py::value_error("noise: interval " + std::to_string(j) + " has sigma2_k2 = " + std::to_string(sigma2[j]) +
                            ", fknee_hz = " + std::to_string(fknee[j]) + ": expected sigma2_k2 > 0, fknee_hz >= 0");
    if (!(alpha[j] > 0 && alpha[j] <= 8) || !(fmin[j] >= 0 && fmin[j] < rate / 2))
      throw py::value_error("noise: interval " + std::to_string(j) + " has alpha = " + std::to_string(alpha[j]) +
                            ", fmin_hz = " + std::to_string(fmin[j]) +
                            ": expected 0 < alpha <= 8 and 0 <= fmin_hz < sample_rate_hz / 2");
    const sim::NoiseParams np{sigma2[j], fknee[j], rate, alpha[j], fmin[j]};
    rows.push_back(inverse_noise_row([&np](double f) { return np.psd(f); }, rate, begin[j + 1] - begin[j], opt));
  }
  return rows;
}

}  // namespace

long rows_lambda(const ArrayArguments& args) {
  if (args.ninv_rows.is_none()) return -1;
  const RealArray rows = RealArray::from(args.ninv_rows, "ninv_rows");
  if (rows.shape().size() != 2 || rows.shape()[1] == 0)
    throw py::value_error("ninv_rows has shape " + shape_text(rows.shape()) + ": expected [n_intervals, lambda_t + 1]");
  return static_cast<long>(rows.shape()[1]) - 1;
}

std::unique_ptr<ArrayShare> array_share(const ArrayArguments& args, const exp::SolverSpec& spec,
                                        const Communicator& comm) {
  auto share = std::make_unique<ArrayShare>();
  exp::TimeDomain& td = share->td;
  IndexArray bounds;
  std::optional<RealArray> weights, psi, rows;
  std::size_t n = 0, k = 0;
  // This process's arrays alone: dtypes and shapes.
  exp::all_or_none(comm, [&] {
    const int nside = args.nside;
    if (nside < 1 || (nside & (nside - 1)) != 0 || nside > 8192)
      throw py::value_error("nside = " + std::to_string(nside) + ": must be a power of two up to 8192");
    share->pixels = IndexArray::from(args.pixels, "pixels");
    if (args.nest) share->pixels.nest_to_ring(args.nside);
    if (share->pixels.shape().size() != 1)
      throw py::value_error("pixels has shape " + shape_text(share->pixels.shape()) +
                            ": expected a 1-d array (n_samples)");
    n = share->pixels.shape()[0];
    if (!args.flags.is_none()) {
      const std::vector<char> flags = flag_bytes(args.flags, n, "flags", "pixels has " + std::to_string(n) + " samples");
      share->pixels.flag(flags);
    }
    bounds = IndexArray::from(args.intervals, "intervals");
    if (bounds.shape().size() != 2 || bounds.shape()[1] != 2)
      throw py::value_error("intervals has shape " + shape_text(bounds.shape()) +
                            ": expected [n_intervals, 2] ([begin, end) per interval)");
    k = bounds.shape()[0];
    if (!args.psi.is_none() && !args.weights.is_none())
      throw py::value_error("psi and weights both given: pass one (weights = 1, cos 2psi, sin 2psi)");
    td.n_stokes = args.psi.is_none() ? 1 : 3;
    if (!args.psi.is_none()) {
      psi = RealArray::from(args.psi, "psi");
      expect_shape("psi", psi->shape(), {n}, "pixels has " + std::to_string(n) + " samples");
    }
    if (!args.weights.is_none()) {
      weights = RealArray::from(args.weights, "weights");
      const auto& ws = weights->shape();
      td.n_stokes = ws.size() == 2 && ws[1] == 1 ? 1 : 3;
      expect_shape("weights", ws, {n, static_cast<std::size_t>(td.n_stokes)},
                   "pixels has " + std::to_string(n) + " samples; 3 columns for I Q U, 1 for I");
    }
    if (args.ninv_rows.is_none() == args.noise.is_none())
      throw py::value_error(
          "the noise model: pass ninv_rows (the N⁻¹ first rows) or noise (PSD parameters), one of them");
    if (!args.ninv_rows.is_none()) {
      rows = RealArray::from(args.ninv_rows, "ninv_rows");
      expect_shape("ninv_rows", rows->shape(), {k, static_cast<std::size_t>(spec.lambda_t) + 1},
                   "intervals has " + std::to_string(k) + " rows, lambda_t = " + std::to_string(spec.lambda_t));
    }
  });
  // Where this share sits in the whole: every process's sample and interval counts.
  const std::array<int64_t, 2> mine{static_cast<int64_t>(n), static_cast<int64_t>(k)};
  const auto all = comm.allgather(mine);
  std::size_t first_sample = 0, first_interval = 0;
  for (int r = 0; r < comm.size(); ++r) {
    const auto s = static_cast<std::size_t>(all[2 * static_cast<std::size_t>(r)]);
    const auto i = static_cast<std::size_t>(all[2 * static_cast<std::size_t>(r) + 1]);
    if (r < comm.rank()) {
      first_sample += s;
      first_interval += i;
    }
    share->total_samples += s;
    share->total_intervals += i;
  }
  exp::all_or_none(comm, [&] {
    td.origin = {kArraySource, first_interval, first_sample};
    exp::validate_not_empty(share->total_samples, td.origin);
    td.nside = args.nside;
    td.lambda_t = static_cast<std::size_t>(spec.lambda_t);
    td.pixels = share->pixels.values();
    const auto b = bounds.values();
    td.interval_begin = exp::interval_offsets(b, n, kArraySource, k > 0 ? b[0] : 0, first_interval);
    if (weights)
      td.qu_weights = exp::qu_weights_from_rows(weights->values(), td.n_stokes, td.interval_begin, td.origin);
    if (psi) {
      share->psi = std::move(*psi);
      td.psi_rad = share->psi.values();
    }
    td.ninv_rows = rows ? exp::band_rows(rows->values(), static_cast<std::size_t>(spec.lambda_t) + 1, td.interval_begin)
                        : psd_rows(args.noise, td.interval_begin, spec);
  });
  return share;
}

}  // namespace mm::py_api
