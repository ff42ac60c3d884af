#pragma once
// A thread's "done with pass p" mark and the wait for another thread's: a short spin, then
// a futex sleep, so that a waiting thread gives its core back to a preempted partner.
//
// The handshake is our own rather than std::atomic::wait: a two-thread pour built on
// libstdc++ 12's wait/notify once stood still with the waiting thread asleep on a mark that
// already held its pass, until a debugger's attach woke it. Here the publisher's store and
// the waiter's sleeper count are both sequentially consistent (so either the waiter sees the
// pass or the publisher sees the sleeper and wakes it), and every sleep is bounded, so a lost
// wake-up, whatever its cause, costs at most kSleepLimitNs rather than the run.
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <ctime>

namespace pb::dem {

struct alignas(64) DoneMark {
  static constexpr int kSpins = 256;
  static constexpr long kSleepLimitNs = 1'000'000;  // 1 ms

  std::atomic<int> pass{0};       ///< the last pass done, modulo 2³²
  std::atomic<int> sleepers{0};   ///< threads in (or entering) a futex wait on `pass`

  /// Marks pass p done and wakes the threads waiting for it.
  void publish(int p) {
    pass.store(p, std::memory_order_seq_cst);
    if (sleepers.load(std::memory_order_seq_cst) != 0) futex(FUTEX_WAKE_PRIVATE, INT_MAX, nullptr);
  }

  /// Returns once pass p is done (its publisher's writes before publish() are then visible).
  void wait_for(int p) {
    for (int spin = 0; spin < kSpins; ++spin)
      if (pass.load(std::memory_order_acquire) == p) return;
    while (pass.load(std::memory_order_acquire) != p) {
      sleepers.fetch_add(1, std::memory_order_seq_cst);
      const int seen = pass.load(std::memory_order_seq_cst);
      if (seen != p) {
        const timespec limit{0, kSleepLimitNs};
        futex(FUTEX_WAIT_PRIVATE, seen, &limit);  // returns at once if pass is no longer `seen`
      }
      sleepers.fetch_sub(1, std::memory_order_seq_cst);
    }
  }

 private:
  long futex(int op, int value, const timespec* timeout) {
    static_assert(sizeof(std::atomic<int>) == sizeof(int) && std::atomic<int>::is_always_lock_free);
    return syscall(SYS_futex, reinterpret_cast<int*>(&pass), op, value, timeout, nullptr, 0);
  }
};

}  // namespace pb::dem
