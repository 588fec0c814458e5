#pragma once
// The samples that P gives no pixel (flagged, pixel −1, or in a pixel the
// rcond cut excluded) marginalised out of the noise weighting: the system
// matrix becomes P_gᵀ N_gg⁻¹ P_g and b = P_gᵀ N_gg⁻¹ d_g, the generalised
// least squares of the unflagged samples g alone, with N_gg their own noise
// covariance (docs/method.md, "Flagged samples"). Simply zeroing those
// samples would keep the map unbiased but weight the rest with G N⁻¹ G,
// whose high-pass filter turns each hole in the 1/f noise into a spike: 6.5×
// the optimum's map variance on a 1/f test problem with 10 % flagged
// (tests/solver/flagged_samples_test.cpp).
//
// N_gg⁻¹ is the Schur complement of N⁻¹'s flagged block f,
//   N_gg⁻¹ = (N⁻¹)_gg − (N⁻¹)_gf K⁻¹ (N⁻¹)_fg,   K = (N⁻¹)_ff,
// so for a TOD y that is zero at f (y = P x, or G d):
//   Pᵀ N_gg⁻¹ y = Pᵀ N⁻¹ y − Pᵀ N⁻¹ ẑ,   ẑ: K⁻¹ (N⁻¹ y)_f put at f, zero elsewhere.
// SystemMatrix records (N⁻¹ y)_f as its band product streams by, solves
// with K (here), and subtracts Pᵀ N⁻¹ ẑ, only on the intervals that hold
// flagged samples: summed directly over their bands where they are few, a
// second band product where they are many. Equivalent to solving for one extra
// amplitude per flagged sample (their marginalisation), without the extra
// unknowns. K is banded (|t − t'| ≤ λ) and sparse, factorised once per
// interval (sparse LDLᵀ, AMD ordering): a contiguous cut of L samples costs
// up to L·min(L, λ) doubles, an isolated glitch one.
#include <Eigen/SparseCholesky>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "solver/inverse_noise.hpp"
#include "solver/pointing.hpp"

namespace mm {

class MarginalSamples {
 public:
  // From P's rows (pixel index −1) and N⁻¹'s bands. An interval whose
  // samples are all flagged takes no part in any product and is left out.
  // Throws std::invalid_argument naming the interval when a K is not
  // positive definite (a band-limited N⁻¹ that is not).
  MarginalSamples(const Pointing& pointing, const InverseNoise& noise);
  MarginalSamples() = default;  // none

  bool empty() const { return slots_.empty(); }
  std::size_t n_slots() const { return slots_.size(); }
  std::size_t samples() const;  // flagged samples marginalised, over the slots
  double factor_bytes() const;  // held by the factors' non-zeros

  // The slot of interval j, or −1 when it has none.
  int slot_of(std::size_t j) const { return slot_of_.empty() ? -1 : slot_of_[j]; }
  std::size_t interval(int slot) const { return slots_[static_cast<std::size_t>(slot)].interval; }
  // Interval-local offsets of the slot's flagged samples, ascending.
  std::span<const std::size_t> offsets(int slot) const { return slots_[static_cast<std::size_t>(slot)].offsets; }
  // w ← K⁻¹ w (w: one value per offset). Safe from several threads on distinct slots.
  void solve(int slot, std::span<double> w) const;

 private:
  struct Slot {
    std::size_t interval = 0;
    std::vector<std::size_t> offsets;
    std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> k;  // not movable itself
  };
  std::vector<int> slot_of_;
  std::vector<Slot> slots_;
};

}  // namespace mm
