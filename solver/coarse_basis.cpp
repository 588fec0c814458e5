#include "solver/coarse_basis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>

#include "solver/coarse_solve.hpp"

namespace mm {

void dense_gram_local(std::span<const double> z, std::span<const double> az, std::size_t n, std::size_t r,
                      const PixelDomain& domain, std::span<double> e) {
  const auto nd = static_cast<Eigen::Index>(n), rd = static_cast<Eigen::Index>(r);
  const Eigen::Map<const Eigen::MatrixXd> zm(z.data(), nd, rd), azm(az.data(), nd, rd);
  Eigen::Map<Eigen::MatrixXd> em(e.data(), rd, rd);
  if (domain.is_unweighted()) {
    em.noalias() = zm.transpose() * azm;
    return;
  }
  em.setZero();
  const auto ns = static_cast<std::size_t>(domain.n_stokes());
  constexpr std::size_t kPixels = 1024;
  Eigen::MatrixXd block;
  for (std::size_t p0 = 0; p0 < domain.n_pixels(); p0 += kPixels) {
    const std::size_t p1 = std::min(domain.n_pixels(), p0 + kPixels);
    const auto r0 = static_cast<Eigen::Index>(p0 * ns), rows = static_cast<Eigen::Index>((p1 - p0) * ns);
    block = zm.middleRows(r0, rows);
    for (std::size_t p = p0; p < p1; ++p)
      block.middleRows(static_cast<Eigen::Index>((p - p0) * ns), static_cast<Eigen::Index>(ns)) *= domain.weight(p);
    em.noalias() += block.transpose() * azm.middleRows(r0, rows);
  }
}

std::size_t orthonormalise(CoarseSpace& z, std::vector<double>* az, const PixelDomain& domain) {
  if (z.is_sparse()) throw std::invalid_argument("orthonormalise: a sparse coarse space is kept as it is");
  const std::size_t n = z.rows(), r = z.dim();
  const auto nd = static_cast<Eigen::Index>(n), rd = static_cast<Eigen::Index>(r);
  std::vector<double> g(r * r);
  dense_gram_local(z.dense_values(), z.dense_values(), n, r, domain, g);
  domain.comm().allreduce_sum(g);
  Eigen::MatrixXd gm = Eigen::Map<Eigen::MatrixXd>(g.data(), rd, rd);
  const InverseSqrtBasis basis = inverse_sqrt_basis(0.5 * (gm + gm.transpose()), kDependent);
  if (basis.b.cols() == 0) throw std::runtime_error("orthonormalise: the coarse space is zero");
  const Eigen::MatrixXd& t = basis.b;
  const Eigen::Index kept = t.cols();
  std::vector<double> zt(n * static_cast<std::size_t>(kept));
  Eigen::Map<Eigen::MatrixXd>(zt.data(), nd, kept).noalias() =
      Eigen::Map<const Eigen::MatrixXd>(z.dense_values().data(), nd, rd) * t;
  const int n_stokes = z.n_stokes();
  z = CoarseSpace::dense_matrix(std::move(zt), n, static_cast<std::size_t>(kept), n_stokes);
  if (az) {
    std::vector<double> azt(n * static_cast<std::size_t>(kept));
    Eigen::Map<Eigen::MatrixXd>(azt.data(), nd, kept).noalias() = Eigen::Map<const Eigen::MatrixXd>(az->data(), nd, rd) * t;
    *az = std::move(azt);
  }
  return static_cast<std::size_t>(basis.dropped);
}

}  // namespace mm
