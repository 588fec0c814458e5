#pragma once
// A dense n × r column-major matrix held in float32, for the two-level
// application's per-iteration passes over Z and C = Z − M_BD A Z: half the
// bytes of double, so at dim Z = 64 (24 MB of doubles on case 1) both fit in
// the last-level cache. Products accumulate in double; only the stored entries
// are rounded (relative 6e-8), which perturbs the preconditioner, not the
// system: PCG still solves A x = b (tests/solver/two_level_test.cpp checks
// the map against the float64 path).
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace mm {

class FloatColumns {
 public:
  FloatColumns() = default;
  // m: (n × r) column-major doubles, rounded to float.
  FloatColumns(std::span<const double> m, std::size_t n, std::size_t r);
  // n × r zeros, to be filled column by column (no n × r double copy needed).
  FloatColumns(std::size_t n, std::size_t r) : n_(n), r_(r), values_(n * r, 0.0f) {}
  // Column j := col, rounded to float.
  void set_column(std::size_t j, std::span<const double> col);

  std::size_t rows() const { return n_; }
  std::size_t cols() const { return r_; }
  bool empty() const { return r_ == 0; }
  std::size_t bytes() const { return values_.size() * sizeof(float); }

  // out += M e.  e: (r), out: (n).
  void add_product(std::span<const double> e, std::span<double> out) const;
  // c = Mᵀ v.  v: (n), c: (r).
  void transpose_product(std::span<const double> v, std::span<double> c) const;

 private:
  // Columns j … j + 3.
  std::array<const float*, 4> group(std::size_t j) const;

  std::size_t n_ = 0, r_ = 0;
  std::vector<float> values_;
};

}  // namespace mm
