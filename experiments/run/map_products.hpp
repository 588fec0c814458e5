#pragma once
// What a map needs beside it to be used (issue 30, docs/experiments.md
// "output"): per solved pixel its hits, the reciprocal condition number of
// its I, Q, U block, the white-noise covariance (Pᵀ diag(N⁻¹) P)⁻¹ (M_BD's
// blocks, 6 entries II IQ IU QQ QU UU; 1 for I) and the binned map
// (Pᵀ diag(N⁻¹) P)⁻¹ Pᵀ diag(N⁻¹) d: the same data weighted as white noise,
// with each interval's weight N⁻¹_tt. A pixel with low rcond or few hits is
// noisy in the GLS map too; docs/experiments.md gives a mask rule.
#include <span>
#include <string>
#include <vector>

#include "experiments/io/fits_maps.hpp"
#include "experiments/run/problem.hpp"

namespace mm::exp {

// Pᵀ diag(N⁻¹) d over the samples that have a pixel (reduced over the
// processes): what the binned map is made of.  tod: (n_samples).
std::vector<double> binned_rhs(const Problem& pb, std::span<const double> tod);

struct MapProducts {
  std::vector<double> hits, rcond;  // (n_pixels)
  std::vector<double> covariance;   // (n_pixels × 6) for I, Q, U; (n_pixels) for I
  std::vector<double> binned;       // (n_pixels × n_stokes), K
  std::size_t covariance_width = 6;
};

// For this process's solved pixels, from the problem and binned_rhs of the
// solve's TOD.
MapProducts map_products(const Problem& pb, std::span<const double> binned_b);

// The map x and its products as the columns of one file, with their FITS
// names and units, in this order: the map (I or I Q U, K_CMB), HITS, RCOND,
// the covariance (II … UU, K_CMB²), the binned map (BINNED_I …, K_CMB). The
// sources point into x and products, which must outlive them.
struct ProductFile {
  FitsHeader header;
  std::vector<PixelColumns> sources;
};
ProductFile product_file(const Problem& pb, std::span<const double> x, const MapProducts& products, int nside);

// The same columns full-sky (NaN outside the solved pixels), held whole (the
// Python Result's arrays). Collective.
struct ProductColumns {
  std::vector<std::vector<double>> maps;
  std::vector<std::string> names, units;
};
ProductColumns product_columns(const Problem& pb, const std::vector<double>& x, const MapProducts& products,
                               int nside);

}  // namespace mm::exp
