#pragma once
// NumPy .npy files (format versions 1.0, 2.0 and 3.0): a magic string, a
// header dict {'descr', 'fortran_order', 'shape'} and the raw array, C order.
// Only what the problem export needs: little-endian '<f8', '<i8' and '<i4'.
// Anything else (another dtype, big-endian, Fortran order, a truncated file)
// is rejected with an NpyError naming the file and what was found.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace mm::exp {

class NpyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class NpyType { f8, i8, i4 };
std::string to_descr(NpyType t);  // "<f8", "<i8", "<i4"
std::size_t item_size(NpyType t);

struct NpyHeader {
  NpyType type = NpyType::f8;
  std::vector<std::size_t> shape;  // () for a scalar
  std::size_t data_offset = 0;     // bytes before the first element

  std::size_t size() const;                  // product of shape
  std::size_t row_size() const;              // product of shape[1:] (1 for 1-d)
  std::string shape_text() const;            // "(4, 3)", as NumPy prints it
};

// Reads and checks the header; also checks that the file holds the whole array.
NpyHeader read_npy_header(const std::string& path);

// Rows [row_begin, row_end) of the first axis (all of a 0-d or empty array
// when the range is [0, shape[0])), C order: (rows × row_size).
std::vector<double> read_npy_f8(const std::string& path, const NpyHeader& h, std::size_t row_begin,
                                std::size_t row_end);
// '<i8' or '<i4' rows, widened to int64.
std::vector<int64_t> read_npy_int(const std::string& path, const NpyHeader& h, std::size_t row_begin,
                                  std::size_t row_end);

// Writes a version 1.0 file (header padded to 64 bytes). values: C order, size = product of shape.
void write_npy(const std::string& path, std::span<const double> values, const std::vector<std::size_t>& shape);
void write_npy(const std::string& path, std::span<const int64_t> values, const std::vector<std::size_t>& shape);
void write_npy(const std::string& path, std::span<const int32_t> values, const std::vector<std::size_t>& shape);

}  // namespace mm::exp
