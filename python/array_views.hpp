#pragma once
// Checked views of numpy arguments. An array whose dtype is the one the
// solver takes (float64, int64) and which is C-contiguous is read where it
// lies (zero-copy); int32 indices are widened into a copy; a non-contiguous
// array is copied once; any other dtype is refused with a TypeError naming
// the argument, as the .npy reader refuses it (docs/data_format.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mm::py_api {

// "[1200, 3]"
std::string shape_text(const std::vector<std::size_t>& shape);

// float64 values.
class RealArray {
 public:
  // obj: a numpy array or anything numpy.asarray takes. name: the argument, for messages.
  static RealArray from(const pybind11::handle& obj, const std::string& name);
  std::span<const double> values() const { return {data_, size_}; }
  const std::vector<std::size_t>& shape() const { return shape_; }

 private:
  pybind11::array keep_;  // the caller's array, or the contiguous copy
  const double* data_ = nullptr;
  std::size_t size_ = 0;
  std::vector<std::size_t> shape_;
};

// int64 values (int32 widened).
class IndexArray {
 public:
  IndexArray() = default;
  IndexArray(IndexArray&&) = default;  // widened_ keeps its buffer: data_ stays valid
  IndexArray& operator=(IndexArray&&) = default;
  IndexArray(const IndexArray&) = delete;  // a copy's data_ would point into the original
  static IndexArray from(const pybind11::handle& obj, const std::string& name);
  std::span<const int64_t> values() const { return {data_, size_}; }
  // NEST indices at nside made RING ones, in a copy of their own; values
  // outside [0, 12 nside²) are kept, for the checks to name them.
  void nest_to_ring(int nside);
  // kFlaggedPixel (−1) where flagged[t], in a copy of their own.
  void flag(std::span<const char> flagged);
  const std::vector<std::size_t>& shape() const { return shape_; }

 private:
  pybind11::array keep_;
  std::vector<int64_t> widened_;  // int32 input
  const int64_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::vector<std::size_t> shape_;
};

// A ValueError unless shape is want: "NAME has shape [..]: expected [..] (why)".
void expect_shape(const std::string& name, const std::vector<std::size_t>& shape, const std::vector<std::size_t>& want,
                  const std::string& why);

// A flags argument (bool or integer, nonzero where a sample is flagged) of n
// samples, as bytes; a TypeError or ValueError naming `name` otherwise.
// n_from: what gave n, for the message ("pixels has 1200 samples").
std::vector<char> flag_bytes(const pybind11::handle& flags, std::size_t n, const std::string& name,
                             const std::string& n_from);

}  // namespace mm::py_api
