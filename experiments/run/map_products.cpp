#include "experiments/run/map_products.hpp"

#include <stdexcept>

#include "experiments/io/fits_maps.hpp"

namespace mm::exp {

std::vector<double> binned_rhs(const Problem& pb, std::span<const double> tod) {
  const Pointing& p = *pb.pointing;
  const InverseNoise& n = *pb.noise;
  if (tod.size() != p.n_samples())
    throw std::invalid_argument("binned_rhs: " + std::to_string(tod.size()) + " samples for a pointing of " +
                                std::to_string(p.n_samples()));
  std::vector<double> b(pb.domain->size(), 0.0), weighted;
  for (std::size_t j = 0; j < n.n_intervals(); ++j) {
    const std::size_t begin = n.interval_begin(j), end = n.interval_end(j);
    const double w = n.block(j).row()[0];  // N⁻¹_tt of the interval
    weighted.assign(tod.begin() + static_cast<long>(begin), tod.begin() + static_cast<long>(end));
    for (double& v : weighted) v *= w;
    p.point_add(weighted.data(), begin, end, b);  // a sample with no pixel adds nothing
  }
  pb.domain->reduce(b);
  return b;
}

MapProducts map_products(const Problem& pb, std::span<const double> binned_b) {
  MapProducts out;
  out.hits = pb.hits;
  out.rcond = pb.rcond;
  const std::span<const double> inv = pb.bd->inverse_blocks();
  out.covariance.assign(inv.begin(), inv.end());
  out.covariance_width = pb.domain->n_stokes() == 3 ? 6 : 1;
  out.binned.assign(binned_b.size(), 0.0);
  pb.bd->apply(binned_b, out.binned);  // (Pᵀ diag(N⁻¹) P)⁻¹ Pᵀ diag(N⁻¹) d
  return out;
}

ProductFile product_file(const Problem& pb, std::span<const double> x, const MapProducts& products, int nside) {
  const PixelDomain& d = *pb.domain;
  const bool iqu = d.n_stokes() == 3;
  const auto ns = static_cast<std::size_t>(d.n_stokes());
  ProductFile f;
  f.header.nside = nside;
  auto add = [&](std::span<const double> values, std::size_t width, std::vector<std::string> names,
                 const std::string& unit) {
    f.sources.push_back({values, width});
    for (auto& n : names) {
      f.header.names.push_back(std::move(n));
      f.header.column_units.push_back(unit);
    }
  };
  add(x, ns, iqu ? std::vector<std::string>{"I_STOKES", "Q_STOKES", "U_STOKES"} : std::vector<std::string>{"I_STOKES"},
      "K_CMB");
  add(products.hits, 1, {"HITS"}, "");
  add(products.rcond, 1, {"RCOND"}, "");
  add(products.covariance, products.covariance_width,
      iqu ? std::vector<std::string>{"II", "IQ", "IU", "QQ", "QU", "UU"} : std::vector<std::string>{"II"}, "K_CMB^2");
  add(products.binned, ns,
      iqu ? std::vector<std::string>{"BINNED_I", "BINNED_Q", "BINNED_U"} : std::vector<std::string>{"BINNED_I"},
      "K_CMB");
  f.header.columns = f.header.names.size();
  return f;
}

ProductColumns product_columns(const Problem& pb, const std::vector<double>& x, const MapProducts& products,
                               int nside) {
  const ProductFile f = product_file(pb, x, products, nside);
  ProductColumns out{{}, f.header.names, f.header.column_units};
  for (const PixelColumns& src : f.sources)
    for (auto& m : full_sky_columns(*pb.domain, src.values, src.width, nside)) out.maps.push_back(std::move(m));
  return out;
}

}  // namespace mm::exp
