#include "experiments/run/preconditioner_setup.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Dense>

#include <chrono>
#include <iterator>

#include "experiments/io/tsv_table.hpp"
#include "solver/clock.hpp"
#include "solver/ritz.hpp"
#include "solver/two_level.hpp"

namespace mm::exp {

namespace {

// Whether Z_S's columns are dependent: G = Z_Sᵀ Z_S singular to 1e-12 of
// its largest eigenvalue (collective: one reduction of dim Z² values).
bool dependent_columns(const CoarseSpace& z, const PixelDomain& domain) {
  std::vector<double> g = z.sparse_gram_local(domain);
  domain.comm().allreduce_sum(g);
  const auto r = static_cast<Eigen::Index>(z.dim());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::Map<Eigen::MatrixXd>(g.data(), r, r),
                                                           Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& v = eig.eigenvalues();
  return v(0) <= 1e-12 * v(r - 1);
}

// TwoLevel on Z (with A Z when has_az: no A-product), and what runs.tsv
// reports of it, into out.
void build_two_level(PreconditionerSetup& out, const Problem& pb, const SolverSpec& spec, CoarseSpace z,
                     std::vector<double> az, bool has_az) {
  const auto variant = spec.variant == "adef2" ? DeflationVariant::adef2 : DeflationVariant::adef1;
  const auto storage = coarse_storage_from_string(spec.coarse_storage);
  auto tl = !has_az ? TwoLevel::build(*pb.bd, std::move(z), *pb.a, variant, storage)
                       : TwoLevel::build_with_products(*pb.bd, std::move(z), std::move(az), *pb.a, variant, storage);
  out.a_products += tl->setup().az_a_products;
  out.dim_z = tl->coarse_space().dim();
  if (tl->setup().dropped_columns > 0)
    spdlog::info("coarse space: {} of its {} Ritz vectors were nearly dependent on the others and dropped; dim Z = {}",
                 tl->setup().dropped_columns, out.dim_z + tl->setup().dropped_columns, out.dim_z);
  if (static_cast<std::size_t>(tl->setup().e_rank) < out.dim_z)
    spdlog::warn("coarse space: E = Zᵀ A Z has rank {} for dim Z = {} (dependent columns, e.g. intervals that "
                 "observe the same pixels alike); its pseudo-inverse is used",
                 tl->setup().e_rank, out.dim_z);
  out.az_s = tl->setup().az_s;
  out.factor_s = tl->setup().factor_s;
  out.correction_s = tl->setup().correction_s;
  out.storage = to_string(tl->storage());
  out.storage_reason = tl->setup().storage_reason;
  out.coarse_gain = tl->setup().coarse_gain;
  if (variant == DeflationVariant::adef2 && spec.start == "deflated")
    out.guard = std::make_unique<DeflationGuard>(*tl, *pb.a);
  out.m = tl.get();
  out.two_level = tl.get();
  out.owned = std::move(tl);
}

}  // namespace

CoarseSpace a_priori_space(const Problem& pb, const SolverSpec& spec, std::string& columns) {
  const auto rank = static_cast<std::size_t>(spec.rank);
  auto binned = [&] {
    columns = "binned";
    return CoarseSpace::a_priori_binned(*pb.pointing, *pb.noise, *pb.bd, rank, pb.domain.get(), pb.first_interval,
                                        pb.total_intervals);
  };
  if (spec.a_priori_columns == "binned") return binned();
  CoarseSpace z = CoarseSpace::a_priori(*pb.pointing, *pb.noise, rank, pb.domain.get(), pb.first_interval,
                                        pb.total_intervals);
  columns = "hit_fractions";
  if (spec.a_priori_columns == "auto" && z.dim() > 1 && dependent_columns(z, *pb.domain)) {
    spdlog::info("coarse space a_priori: the hit fractions of some interval groups coincide (e.g. the slow "
                 "polariser's repetitions); taking each group's binned offset instead (solver.a_priori_columns)");
    return binned();
  }
  return z;
}

PcgOptions solve_options(const SolverSpec& spec, const PreconditionerSetup& pre, bool bd_first,
                         std::span<const double> b, std::vector<double>& x0) {
  PcgOptions popt;
  const bool keep_vectors = bd_first && spec.prior_vectors == "kept";  // else regenerated in the set-up
  popt.keep_lanczos_vectors = keep_vectors;
  popt.keep_lanczos_products = keep_vectors && spec.az_from_krylov;
  if (!bd_first && pre.two_level && spec.start == "deflated") {
    x0 = pre.two_level->deflated_start(b);
    popt.x0 = x0;
    popt.invariant = pre.guard.get();  // A-DEF2: Zᵀ r = 0 held to round-off
  }
  return popt;
}

RestartOptions restart_options(const SolverSpec& spec) {
  return {spec.harvest_iterations,
          {spec.eps_tol, static_cast<std::size_t>(spec.rank)},
          spec.variant == "adef1" ? DeflationVariant::adef1 : DeflationVariant::adef2,
          coarse_storage_from_string(spec.coarse_storage)};
}

double prior_pcg_tolerance(const SolverSpec& spec) {
  return spec.prior_tolerance > 0 ? spec.prior_tolerance : spec.tolerance / 3;
}

PreconditionerSetup setup_preconditioner(const Problem& pb, const SolverSpec& spec, std::span<const double> prior_b,
                                         const SolveResult* lanczos) {
  PreconditionerSetup out;
  out.m = pb.bd.get();
  if (spec.preconditioner == "bd") return out;
  if (spec.preconditioner == "none") {
    out.owned = std::make_unique<IdentityPreconditioner>(pb.domain->size());
    out.m = out.owned.get();
    return out;
  }

  const auto t0 = std::chrono::steady_clock::now();
  out.coarse_space = spec.coarse_space;
  if (spec.coarse_space == "a_posteriori_restart") return out;  // M_BD until the solve harvests Z_D (runner)
  const RitzSelection select{spec.eps_tol, static_cast<std::size_t>(spec.rank)};
  CoarseSpace z;
  std::vector<double> az;  // A Z from the Krylov basis' products, when kept (has_az)
  bool has_az = false;
  if (spec.coarse_space == "a_priori") {
    z = a_priori_space(pb, spec, out.coarse_columns);
  } else {
    RitzSpace rs;
    const double t_prior = now_s();
    if (spec.coarse_space == "a_posteriori") {
      rs = arnoldi_ritz(*pb.a, *pb.bd, prior_b, *pb.domain, spec.tolerance, spec.krylov_steps, select,
                        spec.az_from_krylov);
      out.ritz_s = rs.ritz_s;
      out.prior_s = now_s() - t_prior - rs.ritz_s;
    } else {  // a_posteriori_cg
      SolveResult prior;
      const bool regenerated = spec.prior_vectors == "regenerated";
      if (!lanczos) {
        PcgOptions opt;
        opt.keep_lanczos_vectors = !regenerated;
        opt.keep_lanczos_products = !regenerated && spec.az_from_krylov;
        prior = pcg(*pb.a, *pb.bd, prior_b, *pb.domain, {prior_pcg_tolerance(spec), spec.max_iterations}, nullptr, opt);
        lanczos = &prior;
        rs.a_products = prior.iterations + 1;
        out.prior_s = now_s() - t_prior;
      }
      const double a_products = rs.a_products;
      const double t_ritz = now_s();
      if (regenerated) {
        RitzSelection resolved = select;
        resolved.max_relative_residual = kResolvedRitzResidual;
        rs = regenerated_lanczos_ritz(*lanczos, *pb.a, *pb.bd, prior_b, *pb.domain, resolved, spec.az_from_krylov);
        out.regeneration_mismatch = rs.regeneration_mismatch;
        if (rs.regeneration_mismatch > 0)
          spdlog::warn("coarse space a_posteriori_cg: the solve that regenerated the Lanczos vectors differs from "
                       "the first by up to {:.3g} in α (relative): Z_D is formed from slightly different vectors",
                       rs.regeneration_mismatch);
        rs.a_products += a_products - static_cast<double>(lanczos->iterations + 1);
      } else if (lanczos->lanczos_products.size() >= lanczos->lanczos_vectors.size()) {
        rs = lanczos_rayleigh_ritz(*lanczos, *pb.bd, *pb.domain, select);  // ritz.hpp: why not T_m
      } else {  // az_from_krylov: false, no products to form Vᵀ A V from
        RitzSelection resolved = select;
        resolved.max_relative_residual = kResolvedRitzResidual;
        rs = lanczos_ritz(*lanczos, *pb.domain, resolved);
      }
      if (!regenerated) rs.a_products = a_products;
      out.ritz_s = now_s() - t_ritz;
    }
    out.prior_iterations = static_cast<int>(rs.krylov_dim);
    out.a_products = rs.a_products;
    if (rs.z.dim() == 0) {
      // Nothing to deflate: M_BD is what two-level would reduce to, so solve
      // with it and say so rather than lose the run (and the sweep).
      out.fallback = "no Ritz value below solver.eps_tol = " + fmt_double(spec.eps_tol) + " (smallest " +
                     (rs.all_values.empty() ? std::string("none") : fmt_double(rs.all_values.front())) + " of " +
                     std::to_string(rs.all_values.size()) + "): fell back to M_BD, dim Z = 0";
      spdlog::warn("coarse space {}: {}", spec.coarse_space, out.fallback);
      out.setup_s = seconds_since(t0);
      return out;
    }
    out.ritz_values = rs.values;
    out.ritz_residuals = rs.residuals;
    z = std::move(rs.z);
    out.coarse_columns = "ritz";
    az = std::move(rs.az);
    has_az = rs.has_az;
  }
  build_two_level(out, pb, spec, std::move(z), std::move(az), has_az);
  out.setup_s = seconds_since(t0);
  return out;
}

PreconditionerSetup refine_preconditioner(const Problem& pb, const SolverSpec& spec, const PreconditionerSetup& pre,
                                          SolveResult& solve) {
  const TwoLevel* tl = pre.two_level;
  const std::size_t n = pb.domain->size();
  if (!tl || tl->coarse_space().dense_values().size() != n * tl->coarse_space().dim() || solve.directions.empty())
    throw std::logic_error("refine_preconditioner: needs a dense two-level Z_D and a solve's directions");
  const auto t0 = std::chrono::steady_clock::now();
  // Z_D as TwoLevel holds it (orthonormalised, coarse_basis.hpp), and its
  // A Z_D = M_BD⁻¹ (Z_D − C) from the stored C = Z_D − M_BD A Z_D: the
  // block-diagonal product, no A-product.
  const std::span<const double> z = tl->coarse_space().dense_values();
  std::vector<std::vector<double>> basis, products;
  for (std::size_t j = 0; j < tl->coarse_space().dim(); ++j) {
    basis.emplace_back(z.begin() + static_cast<long>(j * n), z.begin() + static_cast<long>((j + 1) * n));
    std::vector<double> d = tl->correction_column(j);
    for (std::size_t i = 0; i < n; ++i) d[i] = basis.back()[i] - d[i];
    products.emplace_back(n);
    pb.bd->apply_blocks(d, products.back());
  }
  // Moved, not copied: the directions are the refinement's largest memory.
  basis.insert(basis.end(), std::make_move_iterator(solve.directions.begin()),
               std::make_move_iterator(solve.directions.end()));
  products.insert(products.end(), std::make_move_iterator(solve.direction_products.begin()),
                  std::make_move_iterator(solve.direction_products.end()));
  solve.directions.clear();
  solve.direction_products.clear();
  // The directions' norms fall with the residual, over as many orders of
  // magnitude as the solve converged: as unit vectors (the same span) the
  // Gram matrix's dependency cut (kKrylovDependent) measures dependence, not
  // scale, and its round-off is that of unit columns.
  const std::size_t first = tl->coarse_space().dim();
  std::vector<double> norms(basis.size() - first);
  for (std::size_t i = 0; i < norms.size(); ++i) norms[i] = pb.domain->local_dot(basis[first + i], basis[first + i]);
  pb.domain->comm().allreduce_sum(norms);
  for (std::size_t i = 0; i < norms.size(); ++i) {
    if (!(norms[i] > 0)) continue;
    const double scale = 1.0 / std::sqrt(norms[i]);
    for (double& x : basis[first + i]) x *= scale;
    for (double& x : products[first + i]) x *= scale;
  }
  // Every pair below eps_tol (at most rank): by the minimax principle span{Z_D, P}
  // has at least as many as Z_D. Keeping only dim Z of them did no better
  // (docs/performance.md, "Refining Z_D along the series").
  RitzSpace rs = rayleigh_ritz(basis, products, *pb.bd, *pb.domain, {spec.eps_tol, static_cast<std::size_t>(spec.rank)});
  PreconditionerSetup out;
  out.coarse_space = spec.coarse_space;
  if (rs.z.dim() == 0) {  // Z_D is in the basis, so its pairs below eps_tol stay below it: round-off aside
    out.m = pb.bd.get();
    out.fallback = "the refined space has no Ritz value below solver.eps_tol: fell back to M_BD, dim Z = 0";
    return out;
  }
  out.coarse_columns = "ritz";
  out.ritz_values = rs.values;
  out.ritz_residuals = rs.residuals;
  out.prior_iterations = static_cast<int>(basis.size());
  out.ritz_s = seconds_since(t0);
  build_two_level(out, pb, spec, std::move(rs.z), std::move(rs.az), rs.has_az);
  out.setup_s = seconds_since(t0);
  return out;
}

PreconditionerSetup restart_setup(const RestartResult& rr) {
  PreconditionerSetup pre;
  pre.coarse_space = "a_posteriori_restart";
  pre.coarse_columns = "ritz";
  pre.dim_z = rr.dim_z;
  pre.ritz_values = rr.ritz_values;
  pre.ritz_residuals = rr.ritz_residuals;
  pre.prior_iterations = rr.harvest_iterations;
  pre.ritz_s = rr.ritz_s;
  pre.factor_s = rr.factor_s;
  pre.correction_s = rr.correction_s;
  pre.setup_s = rr.ritz_s + rr.factor_s + rr.correction_s;
  pre.storage = rr.storage;
  pre.storage_reason = rr.storage_reason;
  pre.coarse_gain = rr.coarse_gain;
  pre.a_products = rr.restarted ? 2 : 0;  // r_m = b − A x_m, then the restarted PCG's r₀ = b − A x₀
  pre.fallback = rr.fallback;
  return pre;
}

}  // namespace mm::exp
