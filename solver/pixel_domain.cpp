#include "solver/pixel_domain.hpp"

#include <algorithm>
#include <array>

#include "solver/check.hpp"

namespace mm {

PixelDomain::PixelDomain(std::vector<int64_t> sky_pixels, int n_stokes, const Communicator& comm,
                         std::vector<double> weights)
    : sky_pixels_(std::move(sky_pixels)), n_stokes_(n_stokes), comm_(&comm), weights_(std::move(weights)) {
  MM_ASSERT(n_stokes == 1 || n_stokes == 3, "n_stokes must be 1 or 3");
  MM_ASSERT(weights_.empty() || weights_.size() == sky_pixels_.size(), "one weight per pixel");
}

PixelDomain PixelDomain::distributed(std::vector<int64_t> sky_pixels, int n_stokes, const Communicator& comm) {
  if (comm.size() == 1) return PixelDomain(std::move(sky_pixels), n_stokes, comm);
  // Each process's list is ascending and unique: a pixel's count in the
  // gathered lists is the number of processes holding it.
  std::vector<int64_t> all = comm.allgather(sky_pixels);
  std::sort(all.begin(), all.end());
  std::vector<int64_t> union_pixels;
  std::vector<double> count;
  for (int64_t p : all) {
    if (union_pixels.empty() || union_pixels.back() != p) {
      union_pixels.push_back(p);
      count.push_back(0);
    }
    count.back() += 1;
  }
  std::vector<double> weights(sky_pixels.size());
  std::vector<int64_t> index(sky_pixels.size());
  for (std::size_t i = 0; i < sky_pixels.size(); ++i) {
    const auto it = std::lower_bound(union_pixels.begin(), union_pixels.end(), sky_pixels[i]);
    index[i] = it - union_pixels.begin();
    weights[i] = 1.0 / count[static_cast<std::size_t>(index[i])];
  }
  PixelDomain d(std::move(sky_pixels), n_stokes, comm, std::move(weights));
  d.distributed_ = true;
  d.global_index_ = std::move(index);
  d.n_global_ = union_pixels.size();
  return d;
}

void PixelDomain::reduce_blocks(std::span<double> values, std::size_t width) const {
  MM_ASSERT(values.size() == sky_pixels_.size() * width, "reduce_blocks: values do not match the pixels");
  if (!distributed_) {  // serial: the local map is the whole map
    comm_->allreduce_sum(values);
    return;
  }
  // Scatter into the union, sum over processes, gather back.
  global_buffer_.assign(n_global_ * width, 0.0);
  for (std::size_t p = 0; p < sky_pixels_.size(); ++p)
    for (std::size_t k = 0; k < width; ++k)
      global_buffer_[static_cast<std::size_t>(global_index_[p]) * width + k] = values[p * width + k];
  comm_->allreduce_sum(global_buffer_);
  for (std::size_t p = 0; p < sky_pixels_.size(); ++p)
    for (std::size_t k = 0; k < width; ++k)
      values[p * width + k] = global_buffer_[static_cast<std::size_t>(global_index_[p]) * width + k];
}

double PixelDomain::local_dot(std::span<const double> a, std::span<const double> b) const {
  MM_ASSERT(a.size() == size() && b.size() == size(), "pixel vector size mismatch");
  // Pixel by pixel, weighted, in the same order with or without weights: the
  // sum then does not depend on whether the domain is distributed (weights 1
  // multiply exactly), so one process holding all the data gives the serial result.
  const auto ns = static_cast<std::size_t>(n_stokes_);
  double s = 0.0;
  for (std::size_t p = 0; p < sky_pixels_.size(); ++p) {
    double sp = 0.0;
    for (std::size_t k = 0; k < ns; ++k) sp += a[p * ns + k] * b[p * ns + k];
    s += (weights_.empty() ? 1.0 : weights_[p]) * sp;
  }
  return s;
}

void PixelDomain::weight_values(std::span<const double> v, std::span<double> out) const {
  MM_ASSERT(v.size() == out.size(), "weight_values: operand sizes");
  const auto ns = static_cast<std::size_t>(n_stokes_);
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = weight(i / ns) * v[i];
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
