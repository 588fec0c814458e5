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
#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solver/block_diagonal.hpp"
#include "solver/coarse_solve.hpp"
#include "solver/coarse_space.hpp"
#include "solver/preconditioner.hpp"
#include "solver/system_matrix.hpp"

namespace mm {

enum class DeflationVariant { adef1, adef2 };
std::string to_string(DeflationVariant v);

struct TwoLevelSetup {
  double az_s = 0;          // building A Z
  double factor_s = 0;      // E = Zᵀ A Z and its factorisation
  double az_a_products = 0; // cost of A Z in units of one full A-product (samples multiplied / n_samples)
  long e_rank = 0;          // rank of E: dim Z unless columns of Z are dependent (then E⁺ is used)
  double correction_s = 0;  // C = Z − M_BD A Z
};

class TwoLevel final : public Preconditioner {
 public:
  // base, a: must outlive the preconditioner. Throws if E has no positive
  // direction; a singular E (dependent columns of Z) is pseudo-inverted.
  static std::unique_ptr<TwoLevel> build(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a,
                                         DeflationVariant variant);

  std::size_t rows() const override { return z_.rows(); }
  std::size_t cols() const override { return z_.rows(); }
  std::string name() const override { return "two_level"; }

  const CoarseSpace& coarse_space() const { return z_; }
  DeflationVariant variant() const { return variant_; }
  const TwoLevelSetup& setup() const { return setup_; }
  // E = Zᵀ A Z.
  const Eigen::MatrixXd& coarse_matrix() const { return e_; }
  // C = Z − M_BD A Z, column j (length n).
  std::span<const double> correction_column(std::size_t j) const {
    return std::span<const double>(correction_).subspan(j * z_.rows(), z_.rows());
  }

 private:
  TwoLevel(const BlockDiagonal& base, CoarseSpace z, const SystemMatrix& a, DeflationVariant variant);
  void apply_impl(std::span<const double> r, std::span<double> out) const override;

  const BlockDiagonal* base_;
  CoarseSpace z_;
  const PixelDomain* domain_;
  DeflationVariant variant_;
  std::vector<double> correction_;  // (n × r) column-major: A Z during the set-up, then C = Z − M_BD A Z
  Eigen::MatrixXd e_;
  std::optional<CoarseSolve> e_solve_;
  TwoLevelSetup setup_;
  mutable std::vector<double> coarse_;    // (r)
};

}  // namespace mm
