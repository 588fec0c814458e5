#include "solver/coarse_gain.hpp"

#include <algorithm>
#include <vector>

#include "solver/coarse_solve.hpp"

namespace mm {

Eigen::MatrixXd block_gram_local(const CoarseSpace& z, const BlockDiagonal& bd, const PixelDomain& domain) {
  const std::size_t n = z.rows(), r = z.dim();
  const auto rd = static_cast<Eigen::Index>(r);
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(rd, rd);
  if (z.is_sparse()) {
    std::vector<double> b(n);
    for (std::size_t g = 0; g < r; ++g) {
      bd.apply_blocks(z.column(g), b);
      z.apply_transpose_local(b, domain, std::span<double>(f.col(static_cast<Eigen::Index>(g)).data(), r));
    }
    return f;
  }
  // Row blocks of kPixels pixels: M_BD⁻¹ acts within a pixel, so a block of
  // rows of M_BD⁻¹ Z needs only the same rows of Z.
  const auto ns = static_cast<std::size_t>(z.n_stokes());
  constexpr std::size_t kPixels = 1024;
  const Eigen::Map<const Eigen::MatrixXd> zm(z.dense_values().data(), static_cast<Eigen::Index>(n), rd);
  Eigen::MatrixXd zb, bb;
  for (std::size_t p0 = 0; p0 < domain.n_pixels(); p0 += kPixels) {
    const std::size_t p1 = std::min(domain.n_pixels(), p0 + kPixels);
    const auto r0 = static_cast<Eigen::Index>(p0 * ns), rows = static_cast<Eigen::Index>((p1 - p0) * ns);
    zb = zm.middleRows(r0, rows);
    bb.resize(rows, rd);
    for (Eigen::Index g = 0; g < rd; ++g)
      bd.apply_blocks(std::span<const double>(zb.col(g).data(), static_cast<std::size_t>(rows)),
                      std::span<double>(bb.col(g).data(), static_cast<std::size_t>(rows)), p0);
    if (!domain.is_unweighted())
      for (std::size_t p = p0; p < p1; ++p)
        zb.middleRows(static_cast<Eigen::Index>((p - p0) * ns), static_cast<Eigen::Index>(ns)) *= domain.weight(p);
    f.noalias() += zb.transpose() * bb;
  }
  return f;
}

double coarse_gain(const Eigen::MatrixXd& e, const Eigen::MatrixXd& f) {
  // With B = V_k Λ_k^{-1/2} from E (kept directions only), γ is the largest
  // eigenvalue of Bᵀ F B.
  const Eigen::MatrixXd b = inverse_sqrt_basis(e, CoarseSolve::null_tolerance).b;
  if (b.cols() == 0) return 0.0;
  const Eigen::MatrixXd g = b.transpose() * (0.5 * (f + f.transpose())) * b;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(g, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

}  // namespace mm
