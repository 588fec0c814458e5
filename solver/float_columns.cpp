#include "solver/float_columns.hpp"

#include "solver/check.hpp"

namespace mm {

namespace {
// Columns taken together per pass over the rows: the output (or v) is read
// once per group, and four independent sums keep the adders busy.
constexpr std::size_t kGroup = 4;
}  // namespace

FloatColumns::FloatColumns(std::span<const double> m, std::size_t n, std::size_t r)
    : n_(n), r_(r), values_(n * r) {
  MM_ASSERT(m.size() == n * r, "FloatColumns: n × r values");
  for (std::size_t i = 0; i < values_.size(); ++i) values_[i] = static_cast<float>(m[i]);
}

std::array<const float*, 4> FloatColumns::group(std::size_t j) const {
  const float* c0 = values_.data() + j * n_;  // n = 0 (a process without pixels): no element to index
  return {c0, c0 + n_, c0 + 2 * n_, c0 + 3 * n_};
}

void FloatColumns::set_column(std::size_t j, std::span<const double> col) {
  MM_ASSERT(j < r_ && col.size() == n_, "FloatColumns::set_column: column index or length");
  for (std::size_t i = 0; i < n_; ++i) values_[j * n_ + i] = static_cast<float>(col[i]);
}

void FloatColumns::add_product(std::span<const double> e, std::span<double> out) const {
  MM_ASSERT(e.size() == r_ && out.size() == n_, "FloatColumns::add_product operand sizes");
  double* o = out.data();
  std::size_t j = 0;
  for (; j + kGroup <= r_; j += kGroup) {
    const auto [c0, c1, c2, c3] = group(j);
    const double e0 = e[j], e1 = e[j + 1], e2 = e[j + 2], e3 = e[j + 3];
#pragma omp simd
    for (std::size_t i = 0; i < n_; ++i)
      o[i] += (static_cast<double>(c0[i]) * e0 + static_cast<double>(c1[i]) * e1) +
              (static_cast<double>(c2[i]) * e2 + static_cast<double>(c3[i]) * e3);
  }
  for (; j < r_; ++j) {
    const float* c = values_.data() + j * n_;
    const double ej = e[j];
#pragma omp simd
    for (std::size_t i = 0; i < n_; ++i) o[i] += static_cast<double>(c[i]) * ej;
  }
}

void FloatColumns::transpose_product(std::span<const double> v, std::span<double> c) const {
  MM_ASSERT(v.size() == n_ && c.size() == r_, "FloatColumns::transpose_product operand sizes");
  const double* x = v.data();
  std::size_t j = 0;
  for (; j + kGroup <= r_; j += kGroup) {
    const auto [c0, c1, c2, c3] = group(j);
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (std::size_t i = 0; i < n_; ++i) {
      s0 += static_cast<double>(c0[i]) * x[i];
      s1 += static_cast<double>(c1[i]) * x[i];
      s2 += static_cast<double>(c2[i]) * x[i];
      s3 += static_cast<double>(c3[i]) * x[i];
    }
    c[j] = s0;
    c[j + 1] = s1;
    c[j + 2] = s2;
    c[j + 3] = s3;
  }
  for (; j < r_; ++j) {
    const float* cj = values_.data() + j * n_;
    double s = 0;
#pragma omp simd reduction(+ : s)
    for (std::size_t i = 0; i < n_; ++i) s += static_cast<double>(cj[i]) * x[i];
    c[j] = s;
  }
}

}  // namespace mm
