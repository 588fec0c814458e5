#pragma once
// The pixel-domain vector space of the unknowns: which sky pixels are solved for,
// how many Stokes parameters each has, and the two operations that need other
// processes: the sum of partial maps and the dot product. Every pixel-space
// reduction of the solver goes through here.
#include <cstdint>
#include <span>
#include <vector>

#include "solver/communicator.hpp"

namespace mm {

class PixelDomain {
 public:
  // sky_pixels: (n_pixels) HEALPix index of each solved pixel, ascending.
  // weights: (n_pixels) factor of each pixel in dot products, 1 / (number of
  // processes holding it); empty means all ones (serial).
  PixelDomain(std::vector<int64_t> sky_pixels, int n_stokes, const Communicator& comm,
              std::vector<double> weights = {});

  // The pixels this process observes, within the union over all processes:
  // each pixel weighs 1 / (number of processes holding it) in dot products,
  // and reductions sum partial maps over the union (docs/method.md, "Parallel layout").
  // With one process this is the plain constructor.
  static PixelDomain distributed(std::vector<int64_t> sky_pixels, int n_stokes, const Communicator& comm);

  int n_stokes() const { return n_stokes_; }
  std::size_t n_pixels() const { return sky_pixels_.size(); }
  std::size_t size() const { return sky_pixels_.size() * static_cast<std::size_t>(n_stokes_); }
  std::span<const int64_t> sky_pixels() const { return sky_pixels_; }
  const Communicator& comm() const { return *comm_; }
  // Factor of pixel p in dot products (1 in serial).
  double weight(std::size_t p) const { return weights_.empty() ? 1.0 : weights_[p]; }
  // Whether every weight is 1 (no pixel shared with another process).
  bool is_unweighted() const { return weights_.empty(); }
  // out = W v, each value times its pixel's weight.  v, out: (n_pixels × n_stokes).
  void weight_values(std::span<const double> v, std::span<double> out) const;

  // Sums partial maps of all processes in place (one reduction).  map: (n_pixels × n_stokes).
  void reduce(std::span<double> map) const { reduce_blocks(map, static_cast<std::size_t>(n_stokes_)); }
  // The same for any number of values per pixel.  values: (n_pixels × width).
  void reduce_blocks(std::span<double> values, std::size_t width) const;
  // Pixels in the union over all processes (n_pixels() in serial).
  std::size_t n_global_pixels() const { return distributed_ ? n_global_ : sky_pixels_.size(); }

  double dot(std::span<const double> a, std::span<const double> b) const;
  // Two dot products, ⟨a,b⟩ and ⟨c,d⟩, in one reduction.
  std::pair<double, double> dot2(std::span<const double> a, std::span<const double> b, std::span<const double> c,
                                 std::span<const double> d) const;
  // This process's weighted part of ⟨a,b⟩ (summed over processes: dot), for
  // callers that fuse it into a reduction of their own.
  double local_dot(std::span<const double> a, std::span<const double> b) const;

 private:

  std::vector<int64_t> sky_pixels_;
  int n_stokes_;
  const Communicator* comm_;
  std::vector<double> weights_;
  // Distributed only: position of each local pixel in the union, and its size.
  bool distributed_ = false;
  std::vector<int64_t> global_index_;
  std::size_t n_global_ = 0;
  mutable std::vector<double> global_buffer_;
};

}  // namespace mm
