#include "solver/pixel_domain.hpp"

#include <gtest/gtest.h>

namespace mm {
namespace {

// A stand-in for a second process that holds the same partial values: sums double.
class TwoCopies final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 2; }
  void allreduce_sum(std::span<double> v) const override {
    for (auto& x : v) x *= 2;
  }
};

TEST(PixelDomain, DotWeightsEachPixelOnce) {
  // Two processes both holding pixel 1 weight it 1/2 each: counted once overall.
  TwoCopies comm;
  const PixelDomain d({4, 8}, 1, comm, {0.5, 0.5});
  const std::vector<double> a{1, 2}, b{3, 4};
  EXPECT_DOUBLE_EQ(d.dot(a, b), 1 * 3 + 2 * 4);
}

TEST(PixelDomain, Dot2FusesTwoDotsInOneReduction) {
  SerialCommunicator comm;
  const PixelDomain d({1, 2}, 3, comm);
  const std::vector<double> a{1, 2, 3, 4, 5, 6}, b{1, 0, 1, 0, 1, 0};
  const auto [ab, aa] = d.dot2(a, b, a, a);
  EXPECT_DOUBLE_EQ(ab, 1 + 3 + 5);
  EXPECT_DOUBLE_EQ(aa, 91);
  EXPECT_DOUBLE_EQ(ab, d.dot(a, b));
}

TEST(PixelDomain, RejectsVectorsOfTheWrongSize) {
  SerialCommunicator comm;
  const PixelDomain d({1, 2}, 3, comm);
  const std::vector<double> a(5);
  EXPECT_THROW((void)d.dot(a, a), std::logic_error);
}

}  // namespace
}  // namespace mm
