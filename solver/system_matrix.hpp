#pragma once
// A = Pᵀ N⁻¹ P applied matrix-free, and b = Pᵀ N⁻¹ d; samples P gives no pixel
// are marginalised (A = P_gᵀ N_gg⁻¹ P_g, marginal_samples.hpp).
//
// The product runs block by block of the overlap-save Toeplitz product: each
// block de-points the map straight into the FFT buffer, convolves, and points
// the valid outputs back, so no time-stream-length temporary exists. Blocks of
// all intervals are shared out over the threads; each thread accumulates its
// own partial map, and one reduction through the PixelDomain sums processes.
//
// per product: de-pointing of n_samples·(1 + 2λ/B) samples, 2 FFTs of length L
// per block, pointing of n_samples, 1 pixel-space reduction. Samples with no
// pixel (flagged, or in an excluded pixel) are marginalised
// (marginal_samples.hpp): each interval holding some costs a sparse solve
// and a correction, summed directly over the flagged samples' bands where
// they are few (kDirectTermsPerSample), else a second band product.
#include <cstddef>
#include <span>
#include <vector>

#include "solver/fft_plans.hpp"
#include "solver/inverse_noise.hpp"
#include "solver/linear_operator.hpp"
#include "solver/marginal_samples.hpp"
#include "solver/pixel_domain.hpp"
#include "solver/pointing.hpp"

namespace mm {

// Seconds spent in each part of the products made so far (thread 0's view for
// the parts inside the parallel loop).
struct ProductTimings {
  double depoint_s = 0;
  double fft_s = 0;  // forward FFT, spectrum product, backward FFT
  double point_s = 0;
  double reduce_s = 0;
  std::size_t products = 0;
};

class SystemMatrix final : public LinearOperator {
 public:
  // The three objects must outlive the matrix. threads: OpenMP threads per product.
  SystemMatrix(const Pointing& pointing, const InverseNoise& noise, const PixelDomain& domain, int threads = 1);

  std::size_t rows() const override { return domain_->size(); }
  std::size_t cols() const override { return rows(); }

  // y = Pᵀ N⁻¹ P x summed over the intervals j with active[j] != 0 only (the
  // others contribute nothing when P x vanishes on them; used to build A Z for
  // a sparse Z). Reduced over processes like apply.  active: (n_intervals).
  void apply_on_intervals(std::span<const double> x, std::span<double> y, std::span<const char> active) const;

  // b = P_gᵀ N_gg⁻¹ d_g (reduced over processes), g the samples that P gives
  // a pixel: those with none (index −1: flagged, or in an excluded pixel)
  // take no part, and their data, whatever they hold, cannot leak into the
  // map through N⁻¹'s correlations; with A = P_gᵀ N_gg⁻¹ P_g, noise-free data
  // give the input map at every solved pixel (marginal_samples.hpp;
  // docs/method.md, "Flagged samples").  tod: (n_samples), b: (n_pixels × n_stokes).
  void rhs(std::span<const double> tod, std::span<double> b) const;

  const Pointing& pointing() const { return *pointing_; }
  const InverseNoise& noise() const { return *noise_; }
  const PixelDomain& domain() const { return *domain_; }
  int threads() const { return threads_; }
  // The samples with no pixel, marginalised (empty when there are none).
  const MarginalSamples& marginal() const { return marginal_; }

  // Time each product's parts (adds per-part clocks to the hot loop: benchmarks only).
  void set_timing(bool on) const { timing_ = on; }
  const ProductTimings& timings() const { return timings_; }

 private:
  void apply_impl(std::span<const double> x, std::span<double> y) const override;
  void product(std::span<const double> x, std::span<double> y, std::span<const char> active) const;

  // y = Pᵀ N_gg⁻¹ s (marginal_samples.hpp) where s is produced by
  // gather(interval, i0, i1, dst), the interval's samples [i0, i1)
  // (interval-local indices), and is zero at the samples with no pixel.
  // active: (n_intervals) or empty for all.
  template <class Gather>
  void weighted_transpose(Gather&& gather, std::span<double> y, std::span<const char> active = {}) const;
  // y −= Pᵀ N⁻¹ ẑ for the given slots of marginal_ (ẑ in flagged_values_), by
  // direct sums over each flagged sample's band: into y and the partial maps.
  void subtract_direct(const std::vector<int>& slots, std::span<double> y) const;
  // A slot's correction is summed directly while n_f (2λ + 1) is at most this
  // times its interval's samples; beyond, a second band product is cheaper.
  static constexpr double kDirectTermsPerSample = 16;
  // Adds Pᵀ N⁻¹ s of the active intervals into y and the threads' partial
  // maps; record_flagged: also keeps (N⁻¹ s)_f in flagged_values_.
  template <class Gather>
  void accumulate(Gather&& gather, std::span<double> y, std::span<const char> active, bool record_flagged) const;

  struct WorkItem {
    std::size_t interval, block;
  };

  const Pointing* pointing_;
  const InverseNoise* noise_;
  const PixelDomain* domain_;
  int threads_;
  std::vector<WorkItem> items_;
  mutable std::vector<FftBuffer> buffers_;          // one per thread
  mutable std::vector<std::vector<double>> partial_;  // one partial map per thread beyond the first
  MarginalSamples marginal_;                            // the samples with no pixel, marginalised
  mutable std::vector<std::vector<double>> flagged_values_;  // per slot: (N⁻¹ s)_f, then K⁻¹ of it
  mutable bool timing_ = false;
  mutable ProductTimings timings_;
};

}  // namespace mm
