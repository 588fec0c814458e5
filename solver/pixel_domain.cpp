#include "solver/pixel_domain.hpp"

#include <array>

#include "solver/check.hpp"

namespace mm {

PixelDomain::PixelDomain(std::vector<int64_t> sky_pixels, int n_stokes, const Communicator& comm,
                         std::vector<double> weights)
    : sky_pixels_(std::move(sky_pixels)), n_stokes_(n_stokes), comm_(&comm), weights_(std::move(weights)) {
  MM_ASSERT(n_stokes == 1 || n_stokes == 3, "n_stokes must be 1 or 3");
  MM_ASSERT(weights_.empty() || weights_.size() == sky_pixels_.size(), "one weight per pixel");
}

double PixelDomain::local_dot(std::span<const double> a, std::span<const double> b) const {
  MM_ASSERT(a.size() == size() && b.size() == size(), "pixel vector size mismatch");
  double s = 0.0;
  if (weights_.empty()) {
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
  }
  const auto ns = static_cast<std::size_t>(n_stokes_);
  for (std::size_t p = 0; p < weights_.size(); ++p) {
    double sp = 0.0;
    for (std::size_t k = 0; k < ns; ++k) sp += a[p * ns + k] * b[p * ns + k];
    s += weights_[p] * sp;
  }
  return s;
}

double PixelDomain::dot(std::span<const double> a, std::span<const double> b) const {
  std::array<double, 1> v{local_dot(a, b)};
  comm_->allreduce_sum(v);
  return v[0];
}

std::pair<double, double> PixelDomain::dot2(std::span<const double> a, std::span<const double> b,
                                            std::span<const double> c, std::span<const double> d) const {
  std::array<double, 2> v{local_dot(a, b), local_dot(c, d)};
  comm_->allreduce_sum(v);
  return {v[0], v[1]};
}

}  // namespace mm
