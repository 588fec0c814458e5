#pragma once
// A preconditioner is an operator z = M r applying M ≈ A⁻¹. The two-level
// preconditioners (design.md section 3) implement the same interface and wrap
// a base preconditioner and a coarse space.
#include <string>

#include "solver/linear_operator.hpp"

namespace mm {

class Preconditioner : public LinearOperator {
 public:
  // Short name written to result tables: "bd", "two_level", …
  virtual std::string name() const = 0;
};

}  // namespace mm
