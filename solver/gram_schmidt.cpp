#include "solver/gram_schmidt.hpp"

#include <array>
#include <cmath>

#include "solver/check.hpp"

namespace mm {

namespace {

// c[i] = Σ_k v_i[k] x[k] for i < count (this process's part), four vectors a
// sweep: x is read once per four.
void project(const std::vector<std::vector<double>>& basis, std::size_t count, const double* x, std::size_t n,
             double* c) {
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    const double *a = basis[i].data(), *b = basis[i + 1].data(), *d = basis[i + 2].data(), *e = basis[i + 3].data();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (std::size_t k = 0; k < n; ++k) {
      const double xk = x[k];
      s0 += a[k] * xk;
      s1 += b[k] * xk;
      s2 += d[k] * xk;
      s3 += e[k] * xk;
    }
    c[i] = s0;
    c[i + 1] = s1;
    c[i + 2] = s2;
    c[i + 3] = s3;
  }
  for (; i < count; ++i) {
    const double* a = basis[i].data();
    double s = 0;
#pragma omp simd reduction(+ : s)
    for (std::size_t k = 0; k < n; ++k) s += a[k] * x[k];
    c[i] = s;
  }
}

// t −= Σ_i c[i] v_i, four vectors a sweep: t is read and written once per four.
void subtract(const std::vector<std::vector<double>>& basis, std::size_t count, const double* c, double* t,
              std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    const double *a = basis[i].data(), *b = basis[i + 1].data(), *d = basis[i + 2].data(), *e = basis[i + 3].data();
    const double c0 = c[i], c1 = c[i + 1], c2 = c[i + 2], c3 = c[i + 3];
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) t[k] -= c0 * a[k] + c1 * b[k] + c2 * d[k] + c3 * e[k];
  }
  for (; i < count; ++i) {
    const double* a = basis[i].data();
    const double ci = c[i];
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) t[k] -= ci * a[k];
  }
}

double local_dot(const double* a, const double* b, std::size_t n) {
  double s = 0;
#pragma omp simd reduction(+ : s)
  for (std::size_t k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

}  // namespace

std::vector<double> element_weights(const PixelDomain& domain) {
  if (domain.is_unweighted()) return {};
  std::vector<double> ones(domain.size(), 1.0), w(domain.size());
  domain.weight_values(ones, w);
  return w;
}

GramSchmidtResult orthogonalise_twice(const std::vector<std::vector<double>>& basis, std::size_t count,
                                      std::span<double> t, std::span<double> h, const PixelDomain& domain,
                                      std::span<const double> element_weights) {
  const std::size_t n = t.size();
  MM_ASSERT(n == domain.size() && count <= basis.size() && h.size() >= count, "orthogonalise_twice: sizes");
  MM_ASSERT(element_weights.empty() || element_weights.size() == n, "orthogonalise_twice: weights");
  // The inner product is ⟨a, b⟩ = aᵀ W b: the coefficients are those of W t
  // (t itself where every weight is 1).
  std::vector<double> tw(element_weights.empty() ? 0 : n);
  const auto weighted_t = [&]() -> const double* {
    if (tw.empty()) return t.data();
    for (std::size_t k = 0; k < n; ++k) tw[k] = element_weights[k] * t[k];
    return tw.data();
  };
  // One pass's coefficients, and in the last slot ‖t‖² before it: one reduction a pass.
  std::vector<double> c(count + 1);
  GramSchmidtResult out;
  for (int pass = 0; pass < 2; ++pass) {
    const double* x = weighted_t();
    project(basis, count, x, n, c.data());
    c[count] = local_dot(t.data(), x, n);
    domain.comm().allreduce_sum(c);
    if (pass == 0) out.norm_before = std::sqrt(c[count]);
    subtract(basis, count, c.data(), t.data(), n);
    for (std::size_t i = 0; i < count; ++i) h[i] += c[i];
  }
  std::array<double, 1> norm2{local_dot(t.data(), weighted_t(), n)};
  domain.comm().allreduce_sum(norm2);
  out.norm_after = std::sqrt(norm2[0]);
  return out;
}

}  // namespace mm
