#pragma once
// A deflation subspace Z (n × r, n = n_pixels · n_stokes): the columns a
// two-level preconditioner treats exactly (paper section 3.2; docs/two_level.md).
//
// Two storages: sparse I-only columns (the a priori Z_S, whose entry (p, j) is
// the fraction of pixel p's hits in interval group j, so a pixel row holds as
// many non-zeros as groups that see it), and dense columns (the a posteriori
// Z_D, Ritz vectors).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "solver/inverse_noise.hpp"
#include "solver/linear_operator.hpp"
#include "solver/pixel_domain.hpp"
#include "solver/pointing.hpp"

namespace mm {

// c = Mᵀ W v for a dense n × r column-major matrix M, W the pixel-domain
// weights: this process's part (sum c over processes for the whole product).
// One GEMV; the weights are applied to v first only when the domain has them.
void weighted_transpose_product(std::span<const double> matrix, std::size_t r, std::span<const double> v,
                                const PixelDomain& domain, std::span<double> c);

class CoarseSpace {
 public:
  // Z_S: one column per group of consecutive stationary intervals. rank: number
  // of groups, 0 = one per interval; intervals are split into `rank` groups of
  // (nearly) equal count. Every row of the I part sums to 1 (Q, U rows are 0).
  // Distributed: this process holds intervals [first_interval, first_interval +
  // noise.n_intervals()) of total_intervals, and the hits of shared pixels are
  // summed over processes through the domain (0 = serial: all intervals here).
  static CoarseSpace a_priori(const Pointing& pointing, const InverseNoise& noise, std::size_t rank = 0,
                              const PixelDomain* domain = nullptr, std::size_t first_interval = 0,
                              std::size_t total_intervals = 0);
  // The binned map of each interval group's offset: column g = M_BD Pᵀ D 1_g,
  // D = diag(N⁻¹), 1_g the time stream that is 1 on the group's samples.
  // In I it is Z_S weighted by each interval's white-noise level; in Q, U it
  // holds what an offset of those samples looks like through the polariser,
  // so that the slow polariser's repetitions, which Z_S cannot tell apart
  // (identical columns), give independent columns. Dense (n × groups).
  // m_bd: M_BD applied to a map (the block-diagonal preconditioner).
  static CoarseSpace a_priori_binned(const Pointing& pointing, const InverseNoise& noise, const LinearOperator& m_bd,
                                     std::size_t rank = 0, const PixelDomain* domain = nullptr,
                                     std::size_t first_interval = 0, std::size_t total_intervals = 0);
  // Dense columns, each of length n.
  static CoarseSpace dense(std::vector<std::vector<double>> columns, std::size_t n, int n_stokes);
  // Dense, from an n × r column-major matrix (taken over, not copied).
  static CoarseSpace dense_matrix(std::vector<double> column_major, std::size_t n, std::size_t r, int n_stokes);
  // Dense only: the n × r column-major matrix.
  std::span<const double> dense_values() const { return dense_; }

  std::size_t rows() const { return n_; }
  std::size_t dim() const { return dim_; }
  bool is_sparse() const { return sparse_; }
  int n_stokes() const { return n_stokes_; }
  // Which interval group each interval belongs to (a priori only; empty otherwise).
  const std::vector<std::size_t>& group_of_interval() const { return group_of_interval_; }

  // out = Z e.  e: (dim), out: (n), overwritten.
  void apply(std::span<const double> e, std::span<double> out) const;
  // out += Z e.
  void apply_add(std::span<const double> e, std::span<double> out) const;
  // c = Zᵀ W v, W the pixel-domain weights: this process's part of Zᵀ v
  // (sum c over processes for the whole product).  v: (n), c: (dim).
  void apply_transpose_local(std::span<const double> v, const PixelDomain& domain, std::span<double> c) const;
  // Sparse only: the columns with a non-zero in pixel p's I row.
  std::span<const uint32_t> columns_of_pixel(std::size_t p) const {
    return std::span<const uint32_t>(col_).subspan(row_start_[p], row_start_[p + 1] - row_start_[p]);
  }
  // Sparse only: G = Zᵀ W Z (dim × dim, column-major), this process's part
  // (sum over processes for the whole), from each pixel's few entries.
  std::vector<double> sparse_gram_local(const PixelDomain& domain) const;
  // Column j as a dense vector of length n.
  std::vector<double> column(std::size_t j) const;

 private:
  std::size_t n_ = 0, dim_ = 0;
  int n_stokes_ = 1;
  bool sparse_ = false;
  // Sparse: CSR over pixels of the I rows: entries of pixel p in [row_start_[p], row_start_[p+1]).
  std::vector<std::size_t> row_start_;
  std::vector<uint32_t> col_;
  std::vector<double> val_;
  std::vector<std::size_t> group_of_interval_;
  // Dense: column-major, dim_ columns of n_.
  std::vector<double> dense_;
};

}  // namespace mm
