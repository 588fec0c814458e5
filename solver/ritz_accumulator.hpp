#pragma once
// U = V Y and A U = (A V) Y from a stream of basis vectors v_i and their
// products A v_i (a PCG solve's Lanczos vectors, pcg.hpp's LanczosSink),
// for Y (m × k) known before the stream starts: what ritz.hpp's regenerated
// route needs to form Z_D without holding the m vectors. Holds U, A U and a
// block of kBlock incoming vectors of each kind; each full block enters one
// GEMM, so U is read once per kBlock vectors instead of once per vector.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "solver/pcg.hpp"

namespace mm {

class RitzAccumulator final : public LanczosSink {
 public:
  static constexpr std::size_t kBlock = 16;

  // n: the local length of a vector; with_products: also A U from the A v_i.
  RitzAccumulator(Eigen::MatrixXd y, std::size_t n, bool with_products);

  bool wants_products() const override { return with_products_; }
  void on_vector(int i, std::span<const double> v) override;
  void on_product(int i, std::span<const double> av) override;

  // Adds the last, partial blocks. Throws std::logic_error unless exactly
  // Y's m vectors (and, with products, m products) came, in order.
  void finish();

  // n × k, column-major (after finish()).
  std::vector<double>& u() { return u_.values; }
  std::vector<double>& au() { return au_.values; }

 private:
  struct Stream {
    std::vector<double> values;  // the accumulated n × k product
    Eigen::MatrixXd block;       // n × kBlock incoming vectors
    std::size_t seen = 0;        // vectors taken so far
  };
  void take(Stream& s, int i, std::span<const double> v);
  void flush(Stream& s);

  Eigen::MatrixXd y_;
  std::size_t n_;
  bool with_products_;
  Stream u_, au_;
};

}  // namespace mm
