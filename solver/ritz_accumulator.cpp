#include "solver/ritz_accumulator.hpp"

#include <stdexcept>
#include <string>

namespace mm {

RitzAccumulator::RitzAccumulator(Eigen::MatrixXd y, std::size_t n, bool with_products)
    : y_(std::move(y)), n_(n), with_products_(with_products) {
  const auto k = static_cast<std::size_t>(y_.cols());
  const auto rows = static_cast<Eigen::Index>(n_), block = static_cast<Eigen::Index>(kBlock);
  u_.values.assign(n_ * k, 0.0);
  u_.block.resize(rows, block);
  if (with_products_) {
    au_.values.assign(n_ * k, 0.0);
    au_.block.resize(rows, block);
  }
}

void RitzAccumulator::on_vector(int i, std::span<const double> v) { take(u_, i, v); }

void RitzAccumulator::on_product(int i, std::span<const double> av) {
  if (with_products_) take(au_, i, av);
}

void RitzAccumulator::take(Stream& s, int i, std::span<const double> v) {
  if (static_cast<std::size_t>(i) != s.seen || v.size() != n_)
    throw std::logic_error("RitzAccumulator: vector " + std::to_string(i) + " of length " + std::to_string(v.size()) +
                           " where vector " + std::to_string(s.seen) + " of length " + std::to_string(n_) +
                           " was due");
  if (s.seen >= static_cast<std::size_t>(y_.rows()))
    throw std::logic_error("RitzAccumulator: more vectors than Y's " + std::to_string(y_.rows()) + " rows");
  const auto col = static_cast<Eigen::Index>(s.seen % kBlock);
  s.block.col(col) = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n_));
  ++s.seen;
  if (s.seen % kBlock == 0) flush(s);
}

// Adds block · Y's rows of the vectors in the block (the last seen % kBlock,
// or a whole block).
void RitzAccumulator::flush(Stream& s) {
  const std::size_t in_block = s.seen % kBlock == 0 ? kBlock : s.seen % kBlock;
  if (s.seen == 0 || n_ == 0 || y_.cols() == 0) return;
  const auto b = static_cast<Eigen::Index>(in_block), first = static_cast<Eigen::Index>(s.seen - in_block);
  Eigen::Map<Eigen::MatrixXd> acc(s.values.data(), static_cast<Eigen::Index>(n_), y_.cols());
  acc.noalias() += s.block.leftCols(b) * y_.middleRows(first, b);
}

void RitzAccumulator::finish() {
  const auto m = static_cast<std::size_t>(y_.rows());
  if (u_.seen != m || (with_products_ && au_.seen != m))
    throw std::logic_error("RitzAccumulator: " + std::to_string(u_.seen) + " vectors and " +
                           std::to_string(au_.seen) + " products for Y's " + std::to_string(m) + " rows");
  if (u_.seen % kBlock) flush(u_);
  if (with_products_ && au_.seen % kBlock) flush(au_);
}

}  // namespace mm
