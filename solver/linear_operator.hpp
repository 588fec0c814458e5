#pragma once
// A linear operator y = L x (and, where defined, x = Lᵀ y). The public calls
// check sizes and forward to the private virtuals (non-virtual interface), so
// every implementation gets the same checks for free.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

namespace mm {

class LinearOperator {
 public:
  virtual ~LinearOperator() = default;

  virtual std::size_t rows() const = 0;
  virtual std::size_t cols() const = 0;

  // y = L x.  x: (cols), y: (rows), overwritten.
  void apply(std::span<const double> x, std::span<double> y) const {
    check_sizes(x.size(), cols(), y.size(), rows(), "apply");
    apply_impl(x, y);
  }
  // x = Lᵀ y.  y: (rows), x: (cols), overwritten.
  void apply_transpose(std::span<const double> y, std::span<double> x) const {
    check_sizes(y.size(), rows(), x.size(), cols(), "apply_transpose");
    apply_transpose_impl(y, x);
  }

 private:
  virtual void apply_impl(std::span<const double> x, std::span<double> y) const = 0;
  // Operators that are symmetric by construction use apply for the transpose.
  virtual void apply_transpose_impl(std::span<const double> y, std::span<double> x) const { apply_impl(y, x); }

  static void check_sizes(std::size_t in, std::size_t in_expected, std::size_t out, std::size_t out_expected,
                          const char* what) {
    if (in != in_expected || out != out_expected)
      throw std::invalid_argument(std::string("LinearOperator::") + what + ": got input " + std::to_string(in) +
                                  " and output " + std::to_string(out) + ", expected " + std::to_string(in_expected) +
                                  " and " + std::to_string(out_expected));
  }
};

}  // namespace mm
