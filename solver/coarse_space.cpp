#include "solver/coarse_space.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "solver/check.hpp"

namespace mm {

CoarseSpace CoarseSpace::a_priori(const Pointing& pointing, const InverseNoise& noise, std::size_t rank,
                                  const PixelDomain* domain, std::size_t first_interval, std::size_t total_intervals) {
  const std::size_t k_local = noise.n_intervals();
  const std::size_t k = total_intervals ? total_intervals : k_local;
  if (rank == 0 || rank > k) rank = k;
  CoarseSpace z;
  z.sparse_ = true;
  z.n_stokes_ = pointing.n_stokes();
  z.n_ = pointing.cols();
  z.dim_ = rank;
  z.group_of_interval_.resize(k_local);
  for (std::size_t j = 0; j < k_local; ++j) z.group_of_interval_[j] = (first_interval + j) * rank / k;  // contiguous, balanced

  const std::size_t np = pointing.n_pixels();
  const auto pix = pointing.pixel_index();
  z.row_start_.assign(np + 1, 0);
  if (domain && domain->comm().size() > 1) {
    // Distributed: a dense pixel × group table of hits, summed over the
    // processes, so every holder of a pixel gets the same row. (n_pixels × rank
    // doubles: fine for the ranks this layout is used with here.)
    std::vector<double> hits(np * rank, 0.0);
    for (std::size_t j = 0; j < k_local; ++j)
      for (std::size_t t = noise.interval_begin(j); t < noise.interval_end(j); ++t)
        if (pix[t] >= 0) hits[static_cast<std::size_t>(pix[t]) * rank + z.group_of_interval_[j]] += 1.0;
    domain->reduce_blocks(hits, rank);
    for (std::size_t p = 0; p < np; ++p) {
      double total = 0;
      for (std::size_t g = 0; g < rank; ++g) total += hits[p * rank + g];
      for (std::size_t g = 0; g < rank; ++g)
        if (hits[p * rank + g] > 0) {
          z.col_.push_back(static_cast<uint32_t>(g));
          z.val_.push_back(hits[p * rank + g] / total);
        }
      z.row_start_[p + 1] = z.col_.size();
    }
    return z;
  }
  // hits[p][g]: samples of pixel p in group g. Each pixel is seen by few groups,
  // so a small ordered map per pixel, flattened to CSR afterwards.
  std::vector<std::map<uint32_t, double>> hits(np);
  for (std::size_t j = 0; j < k_local; ++j) {
    const auto g = static_cast<uint32_t>(z.group_of_interval_[j]);
    for (std::size_t t = noise.interval_begin(j); t < noise.interval_end(j); ++t)
      if (pix[t] >= 0) hits[static_cast<std::size_t>(pix[t])][g] += 1.0;
  }
  for (std::size_t p = 0; p < np; ++p) {
    double total = 0;
    for (const auto& [g, h] : hits[p]) total += h;
    for (const auto& [g, h] : hits[p]) {
      z.col_.push_back(g);
      z.val_.push_back(h / total);
    }
    z.row_start_[p + 1] = z.col_.size();
  }
  return z;
}

CoarseSpace CoarseSpace::a_priori_binned(const Pointing& pointing, const InverseNoise& noise, const LinearOperator& m_bd,
                                         std::size_t rank, const PixelDomain* domain, std::size_t first_interval,
                                         std::size_t total_intervals) {
  const std::size_t k_local = noise.n_intervals();
  const std::size_t k = total_intervals ? total_intervals : k_local;
  if (rank == 0 || rank > k) rank = k;
  const std::size_t n = pointing.cols();
  const int ns = pointing.n_stokes();
  // Pᵀ D 1_g for every group in one pass over the samples (no time stream
  // held), then each column reduced over processes and multiplied by M_BD.
  std::vector<double> columns(n * rank, 0.0), map(n);
  const auto pix = pointing.pixel_index();
  for (std::size_t j = 0; j < k_local; ++j) {
    double* col = &columns[((first_interval + j) * rank / k) * n];
    const double d = noise.diagonal(j);
    for (std::size_t t = noise.interval_begin(j); t < noise.interval_end(j); ++t) {
      if (pix[t] < 0) continue;
      const auto p = static_cast<std::size_t>(pix[t]);
      if (ns == 1) {
        col[p] += d;
        continue;
      }
      const auto [c, s] = pointing.qu_weight(t);
      col[3 * p] += d;
      col[3 * p + 1] += d * c;
      col[3 * p + 2] += d * s;
    }
  }
  for (std::size_t g = 0; g < rank; ++g) {
    const std::span<double> col = std::span<double>(columns).subspan(g * n, n);
    if (domain) domain->reduce(col);  // every process's share of the group's samples
    std::copy(col.begin(), col.end(), map.begin());
    m_bd.apply(map, col);
  }
  CoarseSpace z = dense_matrix(std::move(columns), n, rank, pointing.n_stokes());
  z.group_of_interval_.resize(k_local);
  for (std::size_t j = 0; j < k_local; ++j) z.group_of_interval_[j] = (first_interval + j) * rank / k;
  return z;
}

CoarseSpace CoarseSpace::dense(std::vector<std::vector<double>> columns, std::size_t n, int n_stokes) {
  CoarseSpace z;
  z.n_ = n;
  z.n_stokes_ = n_stokes;
  z.dim_ = columns.size();
  z.dense_.reserve(n * z.dim_);
  for (const auto& c : columns) {
    if (c.size() != n) throw std::invalid_argument("CoarseSpace::dense: a column of " + std::to_string(c.size()) +
                                                   " entries for " + std::to_string(n) + " rows");
    z.dense_.insert(z.dense_.end(), c.begin(), c.end());
  }
  return z;
}

CoarseSpace CoarseSpace::dense_matrix(std::vector<double> column_major, std::size_t n, std::size_t r, int n_stokes) {
  if (column_major.size() != n * r)
    throw std::invalid_argument("CoarseSpace::dense_matrix: " + std::to_string(column_major.size()) +
                                " values for " + std::to_string(n) + " × " + std::to_string(r));
  CoarseSpace z;
  z.n_ = n;
  z.n_stokes_ = n_stokes;
  z.dim_ = r;
  z.dense_ = std::move(column_major);
  return z;
}

void CoarseSpace::apply(std::span<const double> e, std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  apply_add(e, out);
}

void CoarseSpace::apply_add(std::span<const double> e, std::span<double> out) const {
  MM_ASSERT(e.size() == dim_ && out.size() == n_, "coarse-space operand sizes");
  if (sparse_) {
    const auto ns = static_cast<std::size_t>(n_stokes_);
    for (std::size_t p = 0; p + 1 < row_start_.size(); ++p) {
      double s = 0;
      for (std::size_t i = row_start_[p]; i < row_start_[p + 1]; ++i) s += val_[i] * e[col_[i]];
      out[p * ns] += s;
    }
    return;
  }
  // Dense: one GEMV over the n × r column-major block (a single pass over Z).
  const auto nd = static_cast<Eigen::Index>(n_), rd = static_cast<Eigen::Index>(dim_);
  Eigen::Map<Eigen::VectorXd>(out.data(), nd) +=
      Eigen::Map<const Eigen::MatrixXd>(dense_.data(), nd, rd) * Eigen::Map<const Eigen::VectorXd>(e.data(), rd);
}

void CoarseSpace::apply_transpose_local(std::span<const double> v, const PixelDomain& domain,
                                        std::span<double> c) const {
  MM_ASSERT(v.size() == n_ && c.size() == dim_, "coarse-space operand sizes");
  std::fill(c.begin(), c.end(), 0.0);
  const auto ns = static_cast<std::size_t>(n_stokes_);
  if (sparse_) {
    for (std::size_t p = 0; p + 1 < row_start_.size(); ++p) {
      const double vp = domain.weight(p) * v[p * ns];
      for (std::size_t i = row_start_[p]; i < row_start_[p + 1]; ++i) c[col_[i]] += val_[i] * vp;
    }
    return;
  }
  weighted_transpose_product(dense_, dim_, v, domain, c);
}

void weighted_transpose_product(std::span<const double> matrix, std::size_t r, std::span<const double> v,
                                const PixelDomain& domain, std::span<double> c) {
  const std::size_t n = v.size();
  MM_ASSERT(matrix.size() == n * r && c.size() == r, "weighted_transpose_product operand sizes");
  const auto nd = static_cast<Eigen::Index>(n), rd = static_cast<Eigen::Index>(r);
  const Eigen::Map<const Eigen::MatrixXd> m(matrix.data(), nd, rd);
  if (domain.is_unweighted()) {
    Eigen::Map<Eigen::VectorXd>(c.data(), rd) = m.transpose() * Eigen::Map<const Eigen::VectorXd>(v.data(), nd);
    return;
  }
  Eigen::VectorXd wv(nd);
  domain.weight_values(v, std::span<double>(wv.data(), n));
  Eigen::Map<Eigen::VectorXd>(c.data(), rd) = m.transpose() * wv;
}

std::vector<double> CoarseSpace::sparse_gram_local(const PixelDomain& domain) const {
  MM_ASSERT(sparse_, "sparse_gram_local of a dense coarse space");
  std::vector<double> g(dim_ * dim_, 0.0);
  for (std::size_t p = 0; p + 1 < row_start_.size(); ++p) {
    const double w = domain.weight(p);
    for (std::size_t a = row_start_[p]; a < row_start_[p + 1]; ++a)
      for (std::size_t b = row_start_[p]; b < row_start_[p + 1]; ++b) g[col_[b] * dim_ + col_[a]] += w * val_[a] * val_[b];
  }
  return g;
}

std::vector<double> CoarseSpace::column(std::size_t j) const {
  MM_ASSERT(j < dim_, "column index");
  if (!sparse_)  // a copy of the stored column (Z e_j as a GEMV would read all of Z)
    return {dense_.begin() + static_cast<std::ptrdiff_t>(j * n_), dense_.begin() + static_cast<std::ptrdiff_t>((j + 1) * n_)};
  std::vector<double> e(dim_, 0.0), out(n_);
  e[j] = 1.0;
  apply(e, out);
  return out;
}

}  // namespace mm
