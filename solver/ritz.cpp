#include "solver/ritz.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "solver/clock.hpp"
#include "solver/coarse_solve.hpp"
#include "solver/gram_schmidt.hpp"
#include "solver/ritz_accumulator.hpp"
#include "solver/tridiagonal_eigen.hpp"

namespace mm {

namespace {

// U = V Y (n × k, column-major) from the basis V held as m separate vectors
// and Y (m × k). Blocked over rows: each block of V is gathered once
// (kRows × m, in cache) and multiplied by Y in one GEMM, so V is read once
// whatever k is, instead of once per Ritz vector.
std::vector<double> combine(const std::vector<std::vector<double>>& basis, const Eigen::MatrixXd& y) {
  constexpr std::size_t kRows = 256;
  const std::size_t n = basis.front().size();
  const auto m = y.rows(), k = y.cols();
  std::vector<double> u(n * static_cast<std::size_t>(k));
  Eigen::MatrixXd block(static_cast<Eigen::Index>(kRows), m);
  Eigen::Map<Eigen::MatrixXd> um(u.data(), static_cast<Eigen::Index>(n), k);
  for (std::size_t r0 = 0; r0 < n; r0 += kRows) {
    const auto rows = static_cast<Eigen::Index>(std::min(kRows, n - r0));
    for (Eigen::Index i = 0; i < m; ++i)
      block.col(i).head(rows) = Eigen::Map<const Eigen::VectorXd>(basis[static_cast<std::size_t>(i)].data() + r0, rows);
    um.middleRows(static_cast<Eigen::Index>(r0), rows).noalias() = block.topRows(rows) * y;
  }
  return u;
}

// Divides each of the k columns of u (and of its image au, when given) by the
// column's norm in the domain's (global, weighted) norm, so that every
// process scales its share alike.
void normalise_columns(std::vector<double>& u, std::vector<double>* au, std::size_t n, std::size_t k,
                       const PixelDomain& domain) {
  for (std::size_t j = 0; j < k; ++j) {
    const std::span<double> col(u.data() + j * n, n);
    const double norm = std::sqrt(domain.dot(col, col));
    if (!(norm > 0)) continue;
    for (double& x : col) x /= norm;
    if (au)
      for (std::size_t i = 0; i < n; ++i) (*au)[j * n + i] /= norm;
  }
}

// Z_D from the kept coefficient vectors (each of length m): empty when none is
// kept. products: A v_i of the basis, when known; then az receives A Z_D.
CoarseSpace ritz_vectors(const std::vector<std::vector<double>>& basis, const std::vector<Eigen::VectorXd>& kept,
                         const PixelDomain& domain, const std::vector<std::vector<double>>* products = nullptr,
                         std::vector<double>* az = nullptr, bool* has_az = nullptr) {
  const std::size_t n = basis.front().size();
  if (kept.empty()) return CoarseSpace::dense({}, n, domain.n_stokes());
  Eigen::MatrixXd y(kept.front().size(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j) y.col(static_cast<Eigen::Index>(j)) = kept[j];
  std::vector<double> u = combine(basis, y);
  if (products && az) {
    *az = combine(*products, y);
    if (has_az) *has_az = true;
  }
  normalise_columns(u, products && az ? az : nullptr, n, kept.size(), domain);
  return CoarseSpace::dense_matrix(std::move(u), n, kept.size(), domain.n_stokes());
}

}  // namespace

RitzSpace arnoldi_ritz(const LinearOperator& a, const Preconditioner& m, std::span<const double> b,
                       const PixelDomain& domain, double tol, int max_steps, const RitzSelection& select,
                       bool with_products) {
  const std::size_t n = b.size();
  if (max_steps < 1) throw std::invalid_argument("arnoldi_ritz: max_steps must be >= 1");
  RitzSpace out;
  std::vector<std::vector<double>> w, aw;  // the basis, and A w_j when with_products
  std::vector<double> t(n), q(n);
  const std::vector<double> weights = element_weights(domain);
  m.apply(b, t);
  const double beta0 = std::sqrt(domain.dot(t, t));
  if (beta0 == 0) throw std::invalid_argument("arnoldi_ritz: M b = 0");
  for (double& x : t) x /= beta0;
  w.push_back(t);

  const auto ms = static_cast<Eigen::Index>(max_steps);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(ms + 1, ms);
  // Givens rotations of the GMRES least-squares problem, for the residual estimate.
  std::vector<double> cs, sn;
  std::vector<double> g{beta0};
  int steps = 0;
  for (int j = 0; j < max_steps; ++j) {
    a.apply(w[static_cast<std::size_t>(j)], q);
    if (with_products) aw.push_back(q);
    m.apply(q, t);
    const GramSchmidtResult gs = orthogonalise_twice(
        w, w.size(), t, std::span<double>(h.col(j).data(), static_cast<std::size_t>(j) + 1), domain, weights);
    const double t_norm = gs.norm_before, hn = gs.norm_after;
    h(j + 1, j) = hn;
    steps = j + 1;
    // Residual estimate: apply the previous rotations to column j, then a new one.
    Eigen::VectorXd col = h.col(j).head(j + 2);
    for (int i = 0; i < j; ++i) {
      const double x = cs[static_cast<std::size_t>(i)] * col(i) + sn[static_cast<std::size_t>(i)] * col(i + 1);
      col(i + 1) = -sn[static_cast<std::size_t>(i)] * col(i) + cs[static_cast<std::size_t>(i)] * col(i + 1);
      col(i) = x;
    }
    const double rr = std::hypot(col(j), col(j + 1));
    cs.push_back(rr > 0 ? col(j) / rr : 1.0);
    sn.push_back(rr > 0 ? col(j + 1) / rr : 0.0);
    g.push_back(-sn.back() * g.back());
    g[static_cast<std::size_t>(j)] *= cs.back();
    // An invariant subspace (hn ≈ 0 against what was orthogonalised) ends it too.
    const bool done = std::abs(g.back()) / beta0 < tol || hn <= 1e-12 * t_norm;
    if (done || j + 1 == max_steps) break;
    for (double& x : t) x /= hn;
    w.push_back(t);
  }
  out.krylov_dim = static_cast<std::size_t>(steps);
  out.a_products = steps;
  const double t_ritz = now_s();

  const auto md = static_cast<Eigen::Index>(steps);
  Eigen::EigenSolver<Eigen::MatrixXd> eig(h.topLeftCorner(md, md));
  if (eig.info() != Eigen::Success) throw std::runtime_error("arnoldi_ritz: eigen-decomposition of H_m failed");
  const Eigen::VectorXcd lam = eig.eigenvalues();
  const Eigen::MatrixXcd y = eig.eigenvectors();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(md));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto i, auto k) { return lam(i).real() < lam(k).real(); });
  const double h_next = h(md, md - 1);
  std::vector<Eigen::VectorXd> kept;  // coefficient vectors of the kept Ritz vectors in W_m
  for (auto i : order) {
    out.all_values.push_back(lam(i).real());
    if (!(lam(i).real() < select.eps_tol)) continue;
    if (select.max_dim && kept.size() >= select.max_dim) continue;
    const double resid = std::abs(h_next) * std::abs(y(md - 1, i)) / y.col(i).norm();
    if (!(resid <= select.max_relative_residual * std::abs(lam(i).real()))) continue;  // not resolved yet
    if (lam(i).imag() < 0) continue;  // the conjugate's real and imaginary parts are taken with its twin
    kept.push_back(y.col(i).real());
    out.values.push_back(lam(i).real());
    out.residuals.push_back(resid);
    if (lam(i).imag() > 0 && (!select.max_dim || kept.size() < select.max_dim)) {
      kept.push_back(y.col(i).imag());
      out.values.push_back(lam(i).real());
      out.residuals.push_back(resid);
    }
  }
  out.z = ritz_vectors(w, kept, domain, with_products ? &aw : nullptr, &out.az, &out.has_az);
  out.ritz_s = now_s() - t_ritz;
  return out;
}

namespace {

// T_m's Ritz pairs that lanczos_ritz keeps, from PCG's α, β alone: the
// coefficient vectors Y (m × k), with their values and residual estimates.
struct TridiagonalPairs {
  Eigen::MatrixXd y;
  std::vector<double> values, residuals, all_values;
};

TridiagonalPairs tridiagonal_pairs(const std::vector<double>& alpha, const std::vector<double>& beta,
                                   const RitzSelection& select) {
  const std::size_t m = alpha.size();
  const auto md = static_cast<Eigen::Index>(m);
  // T_m as its diagonal and sub-diagonal: the tridiagonal QR needs no
  // reduction to tridiagonal form (a dense solver would spend 4/3 m³ on it).
  Eigen::VectorXd diag(md), sub(std::max<Eigen::Index>(md - 1, 0));
  for (std::size_t i = 0; i < m; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    diag(ii) = 1.0 / alpha[i] + (i > 0 ? beta[i - 1] / alpha[i - 1] : 0.0);
    if (i + 1 < m) sub(ii) = std::sqrt(beta[i]) / alpha[i];
  }
  const double t_next = std::sqrt(beta[m - 1]) / alpha[m - 1];  // T_{m+1,m}
  // Every eigenvalue, then eigenvectors for the candidates only.
  const Eigen::VectorXd values = tridiagonal_eigenvalues(diag, sub);  // ascending
  TridiagonalPairs out;
  std::vector<double> candidates;  // the cap applies to the resolved ones
  for (Eigen::Index i = 0; i < md; ++i) {
    out.all_values.push_back(values(i));
    if (values(i) < select.eps_tol) candidates.push_back(values(i));
  }
  const Eigen::MatrixXd y = tridiagonal_eigenvectors(diag, sub, candidates);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    const double resid = std::abs(t_next * y(md - 1, j)), lam = candidates[static_cast<std::size_t>(j)];
    if (!(resid <= select.max_relative_residual * std::abs(lam))) continue;  // not resolved yet
    if (select.max_dim && kept.size() >= select.max_dim) break;
    kept.push_back(j);
    out.values.push_back(lam);
    out.residuals.push_back(resid);
  }
  out.y.resize(md, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j) out.y.col(static_cast<Eigen::Index>(j)) = y.col(kept[j]);
  return out;
}

// A RitzSpace holding T_m's kept values and residuals and every Ritz value,
// its Z_D still to be formed from pairs.y.
RitzSpace space_of(TridiagonalPairs& pairs, std::size_t m) {
  RitzSpace out;
  out.krylov_dim = m;
  out.values = std::move(pairs.values);
  out.residuals = std::move(pairs.residuals);
  out.all_values = std::move(pairs.all_values);
  return out;
}

}  // namespace

RitzSpace lanczos_ritz(const SolveResult& r, const PixelDomain& domain, const RitzSelection& select) {
  const std::size_t m = r.alpha.size();
  if (m == 0 || r.lanczos_vectors.size() < m || r.beta.size() < m)
    throw std::invalid_argument("lanczos_ritz: the PCG result holds no Lanczos information (keep_lanczos_vectors)");
  TridiagonalPairs pairs = tridiagonal_pairs(r.alpha, r.beta, select);
  RitzSpace out = space_of(pairs, m);
  std::vector<Eigen::VectorXd> kept;
  for (Eigen::Index j = 0; j < pairs.y.cols(); ++j) kept.push_back(pairs.y.col(j));
  const bool with_products = r.lanczos_products.size() >= m;
  // The basis' first m vectors: combine reads as many as Y has rows.
  out.z = ritz_vectors(r.lanczos_vectors, kept, domain, with_products ? &r.lanczos_products : nullptr, &out.az,
                       &out.has_az);
  return out;
}

RitzSpace regenerated_lanczos_ritz(const SolveResult& first, const LinearOperator& a, const Preconditioner& m,
                                   std::span<const double> b, const PixelDomain& domain, const RitzSelection& select,
                                   bool with_products) {
  const std::size_t steps = first.alpha.size();
  if (steps == 0 || first.beta.size() < steps)
    throw std::invalid_argument("regenerated_lanczos_ritz: the first PCG solve made no iteration");
  TridiagonalPairs pairs = tridiagonal_pairs(first.alpha, first.beta, select);
  RitzSpace out = space_of(pairs, steps);
  out.a_products = static_cast<double>(first.iterations + 1);
  const std::size_t n = b.size(), k = static_cast<std::size_t>(pairs.y.cols());
  if (k == 0) {  // nothing kept: no second solve
    out.z = CoarseSpace::dense({}, n, domain.n_stokes());
    return out;
  }
  const double t0 = now_s();
  RitzAccumulator acc(std::move(pairs.y), n, with_products);
  PcgOptions opt;
  opt.lanczos_sink = &acc;
  // The same solve again, for exactly as many iterations (tolerance 0: no
  // earlier stop), so that it makes the same v_0 … v_{m−1}.
  const SolveResult second = pcg(a, m, b, domain, {0.0, static_cast<int>(steps)}, nullptr, opt);
  acc.finish();
  out.a_products += static_cast<double>(second.iterations + 1);
  for (std::size_t i = 0; i < std::min(steps, second.alpha.size()); ++i)
    out.regeneration_mismatch =
        std::max(out.regeneration_mismatch, std::abs(second.alpha[i] - first.alpha[i]) / std::abs(first.alpha[i]));
  if (second.alpha.size() < steps) out.regeneration_mismatch = std::numeric_limits<double>::infinity();
  std::vector<double> u = std::move(acc.u());
  if (with_products) {
    out.az = std::move(acc.au());
    out.has_az = true;
  }
  normalise_columns(u, with_products ? &out.az : nullptr, n, k, domain);
  out.z = CoarseSpace::dense_matrix(std::move(u), n, k, domain.n_stokes());
  out.ritz_s = now_s() - t0;
  return out;
}

namespace {

// G = Vᵀ W M⁻¹ V and H = Vᵀ W A V (this process's part; W the pixel-domain
// weights) for the basis V and its products A V, both held as m separate
// vectors. Over blocks of pixels: each block of V, A V and bd⁻¹ V is gathered
// once (rows × m, in cache) and enters two GEMMs.
void lanczos_grams_local(const std::vector<std::vector<double>>& v, const std::vector<std::vector<double>>& av,
                         std::size_t m, const BlockDiagonal& bd, const PixelDomain& domain, Eigen::MatrixXd& g,
                         Eigen::MatrixXd& h) {
  constexpr std::size_t kPixels = 256;
  const auto ns = static_cast<std::size_t>(domain.n_stokes());
  const auto md = static_cast<Eigen::Index>(m);
  g = Eigen::MatrixXd::Zero(md, md);
  h = Eigen::MatrixXd::Zero(md, md);
  Eigen::MatrixXd vb, avb, mvb;
  for (std::size_t p0 = 0; p0 < domain.n_pixels(); p0 += kPixels) {
    const std::size_t p1 = std::min(domain.n_pixels(), p0 + kPixels), r0 = p0 * ns, rows = (p1 - p0) * ns;
    const auto rd = static_cast<Eigen::Index>(rows);
    vb.resize(rd, md);
    avb.resize(rd, md);
    mvb.resize(rd, md);
    for (std::size_t i = 0; i < m; ++i) {
      const auto id = static_cast<Eigen::Index>(i);
      vb.col(id) = Eigen::Map<const Eigen::VectorXd>(v[i].data() + r0, rd);
      avb.col(id) = Eigen::Map<const Eigen::VectorXd>(av[i].data() + r0, rd);
      bd.apply_blocks(std::span<const double>(v[i].data() + r0, rows), std::span<double>(mvb.col(id).data(), rows),
                      p0);
    }
    if (!domain.is_unweighted())
      for (std::size_t p = p0; p < p1; ++p)
        vb.middleRows(static_cast<Eigen::Index>((p - p0) * ns), static_cast<Eigen::Index>(ns)) *= domain.weight(p);
    g.noalias() += vb.transpose() * mvb;
    h.noalias() += vb.transpose() * avb;
  }
}

}  // namespace

RitzSpace lanczos_rayleigh_ritz(const SolveResult& r, const BlockDiagonal& bd, const PixelDomain& domain,
                                const RitzSelection& select) {
  if (r.lanczos_vectors.empty() || r.lanczos_products.size() < r.lanczos_vectors.size())
    throw std::invalid_argument(
        "lanczos_rayleigh_ritz: the PCG result holds no Lanczos vectors and products (keep_lanczos_products)");
  return rayleigh_ritz(r.lanczos_vectors, r.lanczos_products, bd, domain, select);
}

RitzSpace rayleigh_ritz(const std::vector<std::vector<double>>& basis, const std::vector<std::vector<double>>& products,
                        const BlockDiagonal& bd, const PixelDomain& domain, const RitzSelection& select) {
  const std::size_t m = basis.size();
  if (m == 0 || products.size() != m) throw std::invalid_argument("rayleigh_ritz: needs a basis and its products A v");
  const std::size_t n = basis.front().size();
  Eigen::MatrixXd g, h;
  lanczos_grams_local(basis, products, m, bd, domain, g, h);
  const auto md = static_cast<Eigen::Index>(m);
  std::vector<double> both(2 * m * m);
  Eigen::Map<Eigen::MatrixXd>(both.data(), md, md) = g;
  Eigen::Map<Eigen::MatrixXd>(both.data() + m * m, md, md) = h;
  domain.comm().allreduce_sum(both);
  g = Eigen::Map<Eigen::MatrixXd>(both.data(), md, md);
  h = Eigen::Map<Eigen::MatrixXd>(both.data() + m * m, md, md);
  g = 0.5 * (g + g.transpose()).eval();
  h = 0.5 * (h + h.transpose()).eval();
  // Bᵀ G B = I on the independent directions of V; the pencil becomes Bᵀ H B.
  const Eigen::MatrixXd b = inverse_sqrt_basis(g, kKrylovDependent).b;
  RitzSpace out;
  out.krylov_dim = m;
  if (b.cols() == 0) {
    out.z = CoarseSpace::dense({}, n, domain.n_stokes());
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b.transpose() * h * b);
  if (eig.info() != Eigen::Success) throw std::runtime_error("lanczos_rayleigh_ritz: eigen-decomposition failed");
  const Eigen::VectorXd& theta = eig.eigenvalues();  // ascending
  std::vector<Eigen::VectorXd> kept;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    out.all_values.push_back(theta(i));
    if (!(theta(i) < select.eps_tol) || (select.max_dim && kept.size() >= select.max_dim)) continue;
    kept.push_back(b * eig.eigenvectors().col(i));
    out.values.push_back(theta(i));
  }
  out.z = ritz_vectors(basis, kept, domain, &products, &out.az, &out.has_az);
  // Residuals of the unit Ritz vectors u: ‖M (A u) − θ u‖.
  std::vector<double> t(n);
  for (std::size_t j = 0; j < kept.size(); ++j) {
    const std::span<const double> u(out.z.dense_values().data() + j * n, n), au(out.az.data() + j * n, n);
    bd.apply(au, t);
    for (std::size_t i = 0; i < n; ++i) t[i] -= out.values[j] * u[i];
    out.residuals.push_back(std::sqrt(domain.dot(t, t)));
  }
  return out;
}

}  // namespace mm
