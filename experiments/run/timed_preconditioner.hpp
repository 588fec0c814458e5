#pragma once
// A preconditioner that times the one it wraps (the per-iteration breakdown of
// the paper's figure 10: preconditioner application beside the A·x parts).
#include <chrono>

#include "solver/preconditioner.hpp"

namespace mm::exp {

class TimedPreconditioner final : public Preconditioner {
 public:
  explicit TimedPreconditioner(const Preconditioner& inner) : inner_(&inner) {}
  std::size_t rows() const override { return inner_->rows(); }
  std::size_t cols() const override { return inner_->cols(); }
  std::string name() const override { return inner_->name(); }
  double seconds() const { return seconds_; }
  int applications() const { return applications_; }

 private:
  void apply_impl(std::span<const double> r, std::span<double> z) const override {
    const auto t0 = std::chrono::steady_clock::now();
    inner_->apply(r, z);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++applications_;
  }
  const Preconditioner* inner_;
  mutable double seconds_ = 0;
  mutable int applications_ = 0;
};

}  // namespace mm::exp
