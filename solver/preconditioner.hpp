#pragma once
// A preconditioner is an operator z = M r applying M ≈ A⁻¹. The two-level
// preconditioners (paper section 3.2; docs/two_level.md) implement the same interface and wrap
// a base preconditioner and a coarse space.
#include <algorithm>
#include <string>

#include "solver/linear_operator.hpp"

namespace mm {

class Preconditioner : public LinearOperator {
 public:
  // Short name written to result tables: "bd", "two_level", …
  virtual std::string name() const = 0;
};

// M = I: plain CG, and the "A" of the paper's figure 1.
class IdentityPreconditioner final : public Preconditioner {
 public:
  explicit IdentityPreconditioner(std::size_t n) : n_(n) {}
  std::size_t rows() const override { return n_; }
  std::size_t cols() const override { return n_; }
  std::string name() const override { return "none"; }

 private:
  void apply_impl(std::span<const double> r, std::span<double> z) const override {
    std::copy(r.begin(), r.end(), z.begin());
  }
  std::size_t n_;
};

}  // namespace mm
