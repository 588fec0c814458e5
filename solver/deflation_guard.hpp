#pragma once
// Holds A-DEF2's invariant Zᵀ r = 0 in finite precision (docs/two_level.md,
// "In finite precision").
//
// From the deflated start, A-DEF2's PCG is CG on the deflated system and
// Zᵀ rᵢ = 0 in every iteration in exact arithmetic. In floating point each
// iteration leaves a little of rᵢ in range(Z) (rounding in A p and in the
// coarse terms; float32 storage of C adds u = 6e-8 of it), and what is left
// stays while ‖rᵢ‖ falls by 1e-6, so relative to ‖rᵢ‖ it grows. The
// preconditioner turns a drift ε into a spurious coarse correction Z E⁻¹ Zᵀ r
// of up to γ·ε of M_BD r (γ the coarse gain, coarse_gain.hpp): with the I
// monopole (γ ≈ 1e5) the solve slowed 9× or stalled. The guard measures
//
//   drift(r) = ‖Qᵀ r‖ / ‖r‖,  Q an orthonormal basis of range(Z)
//            = √(sᵀ G⁺ s) / ‖r‖,  s = Zᵀ r, G = Zᵀ Z (no Q formed),
//
// every iteration, and when it passes τ = 1e-8 restores the invariant with
// the coarse correction
//
//   δ = Z E⁻¹ s:  x ← x + δ,  r ← r − A δ,   so that Zᵀ r ← s − E E⁻¹ s = 0,
//
// one A-product (repeated, up to kMaxPasses in all, while the drift it leaves
// is above τ: E⁻¹ is exact only to E's rounding times its condition number),
// and takes range(Z)'s A-part out of the last direction,
//
//   p ← p − Z E⁻¹ Zᵀ (A p),   so that Zᵀ A p ← 0,
//
// from the A p PCG already holds: without it, the next p = z + β p carries
// the old drift straight back into r (measured: with r alone restored, the
// drift was back above τ the next iteration, nearly every iteration).
//
// τ: on the seed-4, sky-nside-512 grid of docs/two_level.md ("In finite
// precision"; γ ≈ 1.1e5) the solve takes 298–301 iterations for any τ from
// 9e-10 to 1e-4 (48 to 7 restorations), and 2785 unguarded, where the drift
// reaches 3e-3. The drift grows geometrically between restorations, so τ
// sets their number only logarithmically; 1e-8 is the bound history.tsv is
// held to. Cost per iteration: Zᵀ r (sparse Z_S: its non-zeros; dense: one
// pass over n × dim Z doubles) and one reduction of dim Z + 1 values; per
// restoration one A-product, one pass over Z and one more reduction.
#include <Eigen/Dense>
#include <optional>
#include <span>
#include <vector>

#include "solver/coarse_solve.hpp"
#include "solver/pcg.hpp"
#include "solver/system_matrix.hpp"
#include "solver/two_level.hpp"

namespace mm {

class DeflationGuard final : public ResidualInvariant {
 public:
  // m, a: must outlive the guard. Collective (G's reduction). Throws for
  // A-DEF1, which does not keep Zᵀ r = 0.
  DeflationGuard(const TwoLevel& m, const SystemMatrix& a);

  double drift(std::span<const double> r) const override;
  double threshold() const override { return kThreshold; }
  double restore(std::span<double> x, std::span<double> r, const Direction* last) const override;

  static constexpr double kThreshold = 1e-8;
  static constexpr int kMaxPasses = 3;  // corrections of r in one restoration, at most

 private:
  const TwoLevel* m_;
  const SystemMatrix* a_;
  std::optional<CoarseSolve> gram_;  // G = Zᵀ W Z
  mutable Eigen::VectorXd s_;                 // Zᵀ W r of the last drift() call, summed over processes
  mutable std::vector<double> local_;         // its local part and ‖r‖², one reduction
  mutable std::vector<double> step_, product_;  // δ and A δ
};

}  // namespace mm
