#include "experiments/run/memory_phases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <sys/mman.h>

#include "experiments/run/peak_memory.hpp"

namespace mm::exp {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

// 64 MiB written (so resident) and unmapped within one phase: that phase's
// peak holds it, and the next phase's does not. (Mapped directly, so that the
// pages leave whatever the allocator does with freed memory: AddressSanitizer's
// keeps it in quarantine, out of malloc_trim's reach.)
TEST(MemoryPhases, TellsAPhasesPeakFromTheNextOnes) {
  MemoryPhases phases;
  if (!phases.known()) GTEST_SKIP() << "this kernel cannot reset the peak resident size";
  {
    const std::size_t n = 64 * 1024 * 1024;
    void* big = mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(big, MAP_FAILED);
    std::memset(big, 1, n);
    EXPECT_EQ(static_cast<const char*>(big)[n - 1], 1);
    munmap(big, n);
  }
  phases.end_phase("large");
  phases.end_phase("small");
  ASSERT_EQ(phases.peaks().size(), 2u);
  EXPECT_EQ(phases.peaks()[0].first, "large");
  EXPECT_GT(phases.peaks()[0].second - phases.peaks()[1].second, 56 * kMiB);
  EXPECT_EQ(phases.peak(), phases.peaks()[0].second);

  // "large=…;small=…" in whole MiB.
  const SerialCommunicator serial;
  const std::string summary = phases.summary(serial);
  const auto mib = [](double b) { return std::to_string(static_cast<long long>(std::llround(b / kMiB))); };
  EXPECT_EQ(summary, "large=" + mib(phases.peaks()[0].second) + ";small=" + mib(phases.peaks()[1].second));
}

// The private peak leaves out the file-backed pages (the test binary and its
// libraries, resident from the start) and keeps an anonymous mapping's.
TEST(MemoryPhases, PrivatePeakIsThePeakLessTheFilePagesAndKeepsAnonymousMemory) {
  MemoryPhases phases;
  if (!phases.known()) GTEST_SKIP() << "this kernel cannot reset the peak resident size";
  const double file_pages = file_rss_bytes();
  ASSERT_GT(file_pages, 1 * kMiB);  // at least libc and the test binary's touched pages
  {
    const std::size_t n = 32 * 1024 * 1024;
    void* big = mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(big, MAP_FAILED);
    std::memset(big, 1, n);
    munmap(big, n);
  }
  phases.end_phase("mapped");
  EXPECT_GT(phases.private_peak(), 32 * kMiB);
  EXPECT_LE(phases.private_peak(), phases.peak() - file_pages + 1 * kMiB);  // pages faulted in since, at most
  EXPECT_LT(phases.private_peak(), phases.peak());
}

// Under MPI each phase reports its largest process.
class OtherProcessHolds final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 2; }
  int ranks_on_this_node() const override { return 2; }
  void allreduce_sum(std::span<double>) const override {}
  std::vector<int64_t> allgather(std::span<const int64_t> local) const override {
    std::vector<int64_t> all(local.begin(), local.end());
    // The other process: 1 GiB in its first phase, nothing in its second.
    all.push_back(int64_t{1} << 30);
    all.push_back(0);
    return all;
  }
  // Not used by these tests: a call is a failure, not a silent no-op.
  void broadcast(std::span<double>, int) const override { throw std::logic_error("broadcast not expected"); }
  void broadcast(std::span<int64_t>, int) const override { throw std::logic_error("broadcast not expected"); }
  void abort(int) const override {}
};

TEST(MemoryPhases, SummaryTakesEachPhasesLargestProcess) {
  MemoryPhases phases;
  if (!phases.known()) GTEST_SKIP() << "this kernel cannot reset the peak resident size";
  phases.end_phase("a");
  phases.end_phase("b");
  const std::string s = phases.summary(OtherProcessHolds{});
  EXPECT_EQ(s.substr(0, s.find(';')), "a=1024");
  EXPECT_NE(s.substr(s.find(';') + 1), "b=0");  // this process's own peak, not the other's 0
}

TEST(MemoryPhases, NoPhaseEndedSummarisesAsADash) {
  const MemoryPhases phases;
  EXPECT_EQ(phases.summary(SerialCommunicator{}), "-");
}

}  // namespace
}  // namespace mm::exp
