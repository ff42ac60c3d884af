// The machine figures a run's thread count and the benchmarks rely on.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <cmath>
#include <thread>

#include "pb/core/threads.hpp"

namespace {

/// Runs f on a new thread whose affinity mask holds only `cores` of this thread's.
template <class F>
void on_cores(int cores, F f) {
  std::thread t([&] {
    cpu_set_t mine, fewer;
    ASSERT_EQ(sched_getaffinity(0, sizeof(mine), &mine), 0);
    CPU_ZERO(&fewer);
    for (int c = 0, kept = 0; c < CPU_SETSIZE && kept < cores; ++c)
      if (CPU_ISSET(c, &mine)) CPU_SET(c, &fewer), ++kept;
    ASSERT_EQ(pthread_setaffinity_np(pthread_self(), sizeof(fewer), &fewer), 0);
    f();
  });
  t.join();
}

}  // namespace

TEST(Threads, OneAllowedCoreHasNoRoundTripAndOneThread) {
  on_cores(1, [] {
    EXPECT_FALSE(pb::core_round_trip_ns().has_value());
    EXPECT_EQ(pb::available_cores(), 1);
  });
}

TEST(Threads, TwoCoresPassALineBackAndForthInMicrosecondsAtMost) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core";
  on_cores(2, [] {
    const auto ns = pb::core_round_trip_ns();
    if (!ns) GTEST_SKIP() << "a core held by another process for the whole 0.1 s";
    // Two cache-line transfers: tens to hundreds of ns on any machine, never 0 (a pass the
    // partner did not answer) nor a scheduler time slice.
    EXPECT_GT(*ns, 5.0);
    EXPECT_LT(*ns, 20000.0);
  });
}
