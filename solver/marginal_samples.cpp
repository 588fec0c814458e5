#include "solver/marginal_samples.hpp"

#include <stdexcept>
#include <string>

namespace mm {

MarginalSamples::MarginalSamples(const Pointing& pointing, const InverseNoise& noise)
    : slot_of_(noise.n_intervals(), -1) {
  const std::span<const int32_t> pixel = pointing.pixel_index();
  for (std::size_t j = 0; j < noise.n_intervals(); ++j) {
    const std::size_t b = noise.interval_begin(j), e = noise.interval_end(j);
    Slot s;
    s.interval = j;
    for (std::size_t t = b; t < e; ++t)
      if (pixel[t] < 0) s.offsets.push_back(t - b);
    if (s.offsets.empty() || s.offsets.size() == e - b) continue;  // nothing flagged, or nothing left
    const std::span<const double> row = noise.block(j).row();
    const std::size_t lambda = row.size() - 1, m = s.offsets.size();
    std::vector<Eigen::Triplet<double>> entries;
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t c = a; c < m && s.offsets[c] - s.offsets[a] <= lambda; ++c) {
        const double v = row[s.offsets[c] - s.offsets[a]];
        entries.emplace_back(static_cast<int>(c), static_cast<int>(a), v);  // the lower triangle
      }
    Eigen::SparseMatrix<double> k(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    k.setFromTriplets(entries.begin(), entries.end());
    s.k = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(k);
    if (s.k->info() != Eigen::Success || !(s.k->vectorD().minCoeff() > 0))
      throw std::invalid_argument("N⁻¹ of interval " + std::to_string(j) + " restricted to its " + std::to_string(m) +
                                  " flagged samples is not positive definite: the band-limited N⁻¹ is not "
                                  "(solver.lambda_t, solver.apodize)");
    slot_of_[j] = static_cast<int>(slots_.size());
    slots_.push_back(std::move(s));
  }
}

std::size_t MarginalSamples::samples() const {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.offsets.size();
  return n;
}

double MarginalSamples::factor_bytes() const {
  double bytes = 0;
  for (const Slot& s : slots_) bytes += 12.0 * static_cast<double>(s.k->matrixL().nestedExpression().nonZeros());
  return bytes;
}

void MarginalSamples::solve(int slot, std::span<double> w) const {
  const Slot& s = slots_[static_cast<std::size_t>(slot)];
  Eigen::Map<Eigen::VectorXd> v(w.data(), static_cast<Eigen::Index>(w.size()));
  v = s.k->solve(v);
}

}  // namespace mm
