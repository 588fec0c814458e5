#include "solver/pixel_domain.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mm {
namespace {

// A stand-in for a second process that holds the same partial values: sums double.
class TwoCopies final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 2; }
  int ranks_on_this_node() const override { return 2; }
  void allreduce_sum(std::span<double> v) const override {
    for (auto& x : v) x *= 2;
  }
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override {
    std::vector<int64_t> all(local.begin(), local.end());
    all.insert(all.end(), local.begin(), local.end());
    return all;
  }
  // Not used by these tests: a call is a failure, not a silent no-op.
  void broadcast(std::span<double>, int) const override { throw std::logic_error("broadcast not expected"); }
  void broadcast(std::span<int64_t>, int) const override { throw std::logic_error("broadcast not expected"); }
  void abort(int) const override {}
};

// A second process holding pixels 5 and 9 beside this one's 1, 5, 7.
class TwoProcesses final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 2; }
  int ranks_on_this_node() const override { return 2; }
  void allreduce_sum(std::span<double> v) const override {
    // The other process's partial map, in the union's order (1, 5, 7, 9): 0, 10, 0, 20.
    const double other[] = {0, 10, 0, 20};
    ASSERT_EQ(v.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) v[i] += other[i];
  }
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override {
    std::vector<int64_t> all(local.begin(), local.end());
    all.push_back(5);
    all.push_back(9);
    return all;
  }
  // Not used by these tests: a call is a failure, not a silent no-op.
  void broadcast(std::span<double>, int) const override { throw std::logic_error("broadcast not expected"); }
  void broadcast(std::span<int64_t>, int) const override { throw std::logic_error("broadcast not expected"); }
  void abort(int) const override {}
};

TEST(PixelDomain, DistributedWeightsSharedPixelsByTheirHolders) {
  TwoProcesses comm;
  const PixelDomain d = PixelDomain::distributed({1, 5, 7}, 1, comm);
  EXPECT_EQ(d.n_global_pixels(), 4u);
  EXPECT_DOUBLE_EQ(d.weight(0), 1.0);
  EXPECT_DOUBLE_EQ(d.weight(1), 0.5);  // pixel 5 is held by both
  EXPECT_DOUBLE_EQ(d.weight(2), 1.0);
}

TEST(PixelDomain, DistributedReductionSumsPartialMapsOverTheUnion) {
  TwoProcesses comm;
  const PixelDomain d = PixelDomain::distributed({1, 5, 7}, 1, comm);
  std::vector<double> map{1, 2, 3};
  d.reduce(map);
  EXPECT_EQ(map, (std::vector<double>{1, 12, 3}));  // pixel 5: 2 here + 10 there
}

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
