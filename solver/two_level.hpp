#pragma once
// Two-level (deflation) preconditioners, paper section 3.2 and appendix B:
//
//   A-DEF1:  M = M_BD (I − A Z E⁻¹ Zᵀ) + Z E⁻¹ Zᵀ          (paper eq. 2)
//   A-DEF2:  M = (I − Z E⁻¹ Zᵀ A) M_BD + Z E⁻¹ Zᵀ          (appendix B)
//   E = Zᵀ A Z  (r × r), factorised once (pseudo-inverted if singular: coarse_solve.hpp).
//
// Both are applied as M_BD r plus a rank-r term, with C = Z − M_BD A Z
// formed once in the set-up (M_BD is symmetric):
//   A-DEF1:  M r = M_BD r + C E⁻¹ Zᵀ r
//   A-DEF2:  M r = M_BD r + Z E⁻¹ Cᵀ r
// Set-up: A Z (r A-products, fewer for a sparse Z: only the intervals that see
// a column's pixels are multiplied), E and its factorisation, C (r M_BD).
// Per application: 1 M_BD, one product with Zᵀ or Cᵀ (1 reduction of r
// values), E⁻¹ (r² flops), one with C or Z. A dense Z costs two passes over
// n × r matrices; a sparse Z_S one dense pass (over C).
//
// Storage of those n × r matrices (C, and Z when dense) for the application:
// float32 halves the bytes each application streams; the set-up (A Z, E, C)
// is in double either way. Rounding them to float32 (relative u = 2⁻²⁴)
// moves the coarse correction by up to u·γ·√dim Z of M_BD r, γ the coarse
// gain (coarse_gain.hpp). `automatic`, the default, takes float32 only where
// dim Z ≥ kFloat32MinDim (below it the passes over n × dim Z values are a
// small part of an iteration) and that bound is below the variant's limit,
// float64 otherwise, and says why (TwoLevelSetup::storage_reason):
//   A-DEF2: kFloat32LimitAdef2 = 1e-8, the drift of Zᵀ r that the deflation
//     guard allows (deflation_guard.hpp): the same rounding puts up to that
//     bound into ‖Qᵀ r‖/‖r‖ each iteration, and every restoration costs an
//     A-product. As u > 1e-8, A-DEF2 takes float64 whenever asked to choose.
//     Measured (docs/two_level.md, "In finite precision"): float32 with a
//     dense Z_D needed a restoration every iteration, with Z_S's C 1 in 4.
//   A-DEF1: kFloat32LimitAdef1 = 1e-4 of M_BD r, a perturbation of M that
//     PCG absorbs.
// float64 keeps the exact identities (M A Z = Z to round-off).
#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solver/block_diagonal.hpp"
#include "solver/coarse_gain.hpp"
#include "solver/coarse_solve.hpp"
#include "solver/coarse_space.hpp"
#include "solver/float_columns.hpp"
#include "solver/preconditioner.hpp"
#include "solver/system_matrix.hpp"

namespace mm {

enum class DeflationVariant { adef1, adef2 };
std::string to_string(DeflationVariant v);

// automatic: chosen by the rounding error bound above (TwoLevel::storage()
// then says which). Spelt "auto" in experiment files.
enum class CoarseStorage { automatic, float32, float64 };
std::string to_string(CoarseStorage s);
// Throws std::invalid_argument naming the accepted values.
CoarseStorage coarse_storage_from_string(const std::string& s);

// The automatic storage's rule (see above).
inline constexpr double kFloat32LimitAdef2 = 1e-8, kFloat32LimitAdef1 = 1e-4;
inline constexpr std::size_t kFloat32MinDim = 8;

struct TwoLevelSetup {
  double az_s = 0;          // building A Z
  double factor_s = 0;      // E = Zᵀ A Z and its factorisation
  double az_a_products = 0; // cost of A Z in units of one full A-product (samples multiplied / n_samples)
  long e_rank = 0;          // rank of E: dim Z unless columns of Z are dependent (then E⁺ is used)
  double correction_s = 0;  // C = Z − M_BD A Z
  double coarse_gain = 0;   // γ (coarse_gain.hpp)
  std::size_t dropped_columns = 0;  // dense Z: nearly dependent directions dropped (coarse_basis.hpp)
  std::string storage_reason;  // why the storage is what it is ("asked for", or the automatic rule's numbers)
};

class TwoLevel final : public Preconditioner {
 public:
  // base, a: must outlive the preconditioner. Throws if E has no positive
  // direction; a singular E (dependent columns of Z) is pseudo-inverted.
  static std::unique_ptr<TwoLevel> build(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a,
                                         DeflationVariant variant, CoarseStorage storage = CoarseStorage::automatic);
  // The same with A Z already known (n × dim Z, column-major; e.g. from PCG's
  // own products, RitzSpace::az): no A-product.
  static std::unique_ptr<TwoLevel> build_with_products(const BlockDiagonal& base, CoarseSpace z, std::vector<double> az,
                                                       const SystemMatrix& a, DeflationVariant variant,
                                                       CoarseStorage storage = CoarseStorage::automatic);

  std::size_t rows() const override { return z_.rows(); }
  std::size_t cols() const override { return z_.rows(); }
  std::string name() const override { return "two_level"; }

  const CoarseSpace& coarse_space() const { return z_; }
  DeflationVariant variant() const { return variant_; }
  CoarseStorage storage() const { return storage_; }  // float32 or float64, never automatic
  const TwoLevelSetup& setup() const { return setup_; }
  // E = Zᵀ A Z.
  const Eigen::MatrixXd& coarse_matrix() const { return e_; }
  // C = Z − M_BD A Z, column j (length n), as stored (rounded to float32 under that storage).
  std::vector<double> correction_column(std::size_t j) const;
  // x₀ = Z E⁻¹ Zᵀ b (Z in double, whatever the storage): the start that makes
  // Zᵀ r₀ = 0, so that A-DEF2's PCG is CG on the deflated system (docs/two_level.md,
  // "The deflated start"). Collective: one reduction of dim Z values.
  std::vector<double> deflated_start(std::span<const double> b) const;
  // E⁻¹ c (E⁺ c for a singular E).
  Eigen::VectorXd coarse_solve(const Eigen::VectorXd& c) const { return e_solve_->solve(c); }

 private:
  TwoLevel(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a, DeflationVariant variant,
           CoarseStorage storage, std::optional<std::vector<double>> az);
  void apply_impl(std::span<const double> r, std::span<double> out) const override;
  // c = Mᵀ W r for M the stored C (of_c) or Z: this process's part.
  void stored_transpose_product(bool of_c, std::span<const double> r, std::span<double> c) const;
  // out += M e for M the stored C (of_c) or Z.
  void stored_add_product(bool of_c, std::span<const double> e, std::span<double> out) const;
  // The storage for `asked` (automatic: by the rule above), with its reason.
  CoarseStorage resolve_storage(CoarseStorage asked);

  const BlockDiagonal* base_;
  CoarseSpace z_;
  const PixelDomain* domain_;
  DeflationVariant variant_;
  CoarseStorage storage_ = CoarseStorage::float64;
  std::vector<double> correction_;  // (n × r) column-major: A Z during the set-up, then C (float64 only)
  FloatColumns correction_f_;       // C (float32 only)
  FloatColumns z_f_;                // a dense Z (float32 under A-DEF1 only)
  Eigen::MatrixXd e_;
  std::optional<CoarseSolve> e_solve_;
  TwoLevelSetup setup_;
  mutable std::vector<double> coarse_;    // (r)
  mutable std::vector<double> weighted_;  // (n) W r, when the domain has weights (float32 only)
};

}  // namespace mm
