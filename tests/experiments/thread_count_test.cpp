// solver.threads: auto, the rule that shares a machine's cores among its processes.
#include "experiments/spec/thread_count.hpp"

#include <gtest/gtest.h>

namespace mm::exp {
namespace {

TEST(AutoThreads, ALoneProcessTakesEveryCoreItMayUse) {
  EXPECT_EQ(auto_threads(2, 2, 1, nullptr), 2);
  EXPECT_EQ(auto_threads(16, 16, 1, nullptr), 16);
  EXPECT_EQ(auto_threads(3, 16, 1, nullptr), 3);  // taskset or a cgroup leaves it 3
}

TEST(AutoThreads, ProcessesOnOneMachineShareItsCoresWithoutOversubscribing) {
  EXPECT_EQ(auto_threads(16, 16, 4, nullptr), 4);  // mpirun --bind-to none
  EXPECT_EQ(auto_threads(4, 16, 4, nullptr), 4);   // bound to 4 cores each
  EXPECT_EQ(auto_threads(1, 2, 2, nullptr), 1);    // bound to a core each
  EXPECT_EQ(auto_threads(2, 2, 3, nullptr), 1);    // oversubscribed: never 0
  EXPECT_EQ(auto_threads(16, 16, 3, nullptr), 5);
}

TEST(AutoThreads, OmpNumThreadsWinsWhenItIsAPositiveInteger) {
  EXPECT_EQ(auto_threads(2, 2, 1, "1"), 1);
  EXPECT_EQ(auto_threads(2, 2, 2, "3"), 3);
  for (const char* ignored : {"", "0", "-2", "two", "4,2", "2 "}) EXPECT_EQ(auto_threads(2, 2, 1, ignored), 2) << ignored;
}

TEST(AutoThreads, ResolvingSetsOnlyTheRunsThatAskForAuto) {
  ExperimentSpec spec;
  spec.runs.resize(2);
  spec.runs[0].solver.threads = 0;
  spec.runs[1].solver.threads = 7;
  const SerialCommunicator serial;
  resolve_auto_threads(spec, serial);
  EXPECT_EQ(spec.runs[0].solver.threads, threads_for_this_process(serial));
  EXPECT_GE(spec.runs[0].solver.threads, 1);
  EXPECT_EQ(spec.runs[1].solver.threads, 7);
}

}  // namespace
}  // namespace mm::exp
