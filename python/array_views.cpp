#include "python/array_views.hpp"

#include "solver/pointing.hpp"

#include <healpix_cxx/healpix_base.h>

namespace mm::py_api {

namespace py = pybind11;

namespace {

py::array as_array(const py::handle& obj, const std::string& name) {
  if (obj.is_none()) throw py::type_error(name + ": expected an array, got None");
  py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error(name + ": expected an array, got " + py::repr(py::type::of(obj)).cast<std::string>());
  return a;
}

std::vector<std::size_t> shape_of(const py::array& a) {
  std::vector<std::size_t> s;
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s.push_back(static_cast<std::size_t>(a.shape(k)));
  return s;
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// Native byte order: numpy's '=' or '|', or '<' on this little-endian machine.
bool native(const py::array& a) {
  const char order = a.dtype().attr("byteorder").cast<std::string>()[0];
  return order == '=' || order == '|' || order == '<';
}

}  // namespace

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

RealArray RealArray::from(const py::handle& obj, const std::string& name) {
  py::array a = as_array(obj, name);
  if (!a.dtype().is(py::dtype::of<double>()) || !native(a))
    throw py::type_error(name + ": expected dtype float64, got " + dtype_text(a) + " (convert with numpy.asarray(" +
                         name + ", dtype=numpy.float64))");
  RealArray r;
  r.shape_ = shape_of(a);
  // Zero-copy when C-contiguous; otherwise one contiguous copy.
  r.keep_ = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  r.data_ = static_cast<const double*>(r.keep_.data());
  r.size_ = static_cast<std::size_t>(r.keep_.size());
  return r;
}

IndexArray IndexArray::from(const py::handle& obj, const std::string& name) {
  py::array a = as_array(obj, name);
  IndexArray r;
  r.shape_ = shape_of(a);
  if (a.dtype().is(py::dtype::of<int64_t>()) && native(a)) {
    r.keep_ = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    r.data_ = static_cast<const int64_t*>(r.keep_.data());
    r.size_ = static_cast<std::size_t>(r.keep_.size());
    return r;
  }
  if (a.dtype().is(py::dtype::of<int32_t>()) && native(a)) {
    const auto c = py::array_t<int32_t, py::array::c_style | py::array::forcecast>::ensure(a);
    const auto* p = static_cast<const int32_t*>(c.data());
    r.widened_.assign(p, p + c.size());
    r.data_ = r.widened_.data();
    r.size_ = r.widened_.size();
    return r;
  }
  throw py::type_error(name + ": expected dtype int64 or int32, got " + dtype_text(a));
}

void IndexArray::nest_to_ring(int nside) {
  const T_Healpix_Base<int64_t> base(nside, NEST, SET_NSIDE);
  const int64_t npix = base.Npix();
  std::vector<int64_t> ring(data_, data_ + size_);
  for (auto& p : ring)
    if (p >= 0 && p < npix) p = base.nest2ring(p);
  widened_ = std::move(ring);
  keep_ = py::array();
  data_ = widened_.data();
}

void IndexArray::flag(std::span<const char> flagged) {
  std::vector<int64_t> own(data_, data_ + size_);
  for (std::size_t t = 0; t < own.size() && t < flagged.size(); ++t)
    if (flagged[t]) own[t] = kFlaggedPixel;
  widened_ = std::move(own);
  keep_ = py::array();
  data_ = widened_.data();
}

void expect_shape(const std::string& name, const std::vector<std::size_t>& shape, const std::vector<std::size_t>& want,
                  const std::string& why) {
  if (shape != want)
    throw py::value_error(name + " has shape " + shape_text(shape) + ": expected " + shape_text(want) +
                          (why.empty() ? "" : " (" + why + ")"));
}

std::vector<char> flag_bytes(const pybind11::handle& flags, std::size_t n, const std::string& name,
                             const std::string& n_from) {
  namespace py = pybind11;
  const py::array given = py::array::ensure(flags);
  const char kind = given ? given.dtype().kind() : '?';
  if (!given || (kind != 'b' && kind != 'i' && kind != 'u'))
    throw py::type_error(name + ": expected a bool or integer array (n_samples), nonzero where a sample is flagged, got " +
                         py::repr(py::type::of(flags)).cast<std::string>() +
                         (given ? " of dtype " + py::str(given.dtype()).cast<std::string>() : std::string()));
  const auto b = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(given);
  std::vector<std::size_t> shape(b.shape(), b.shape() + b.ndim());
  expect_shape(name, shape, {n}, n_from);
  return std::vector<char>(b.data(), b.data() + n);
}

}  // namespace mm::py_api
