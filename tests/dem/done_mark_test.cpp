// The engine's thread marks (engine/done_mark.hpp): a waiter returns once the pass it waits
// for is published, sees what the publisher wrote before it, and is not held up by passes
// published before or after.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "engine/done_mark.hpp"

namespace pb::dem {
namespace {

TEST(DoneMark, APassPublishedBeforeTheWaitReturnsAtOnce) {
  DoneMark m;
  m.publish(7);
  m.wait_for(7);  // would sleep in 1 ms slices forever if the mark were not read
  EXPECT_EQ(m.pass.load(), 7);
  EXPECT_EQ(m.sleepers.load(), 0);
}

TEST(DoneMark, ASleepingWaiterIsWokenAndSeesThePublishersWrites) {
  DoneMark m;
  int payload = 0;
  int seen = -1;
  std::thread waiter([&] {
    m.wait_for(1);
    seen = payload;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // long past the spin: asleep
  payload = 42;
  m.publish(1);
  waiter.join();
  EXPECT_EQ(seen, 42);
  EXPECT_EQ(m.sleepers.load(), 0);
}

// Two threads hand passes back and forth, each doing a varying amount of work before its
// publish, so that the waits end in the spin, in the futex sleep and on either side of
// the handshake; every pass's data must arrive, in order.
TEST(DoneMark, PingPongDeliversEveryPassInOrder) {
  constexpr int kPasses = 20000;
  DoneMark ping, pong;
  std::vector<int> sent(kPasses + 1, 0), echoed(kPasses + 1, 0);
  auto work = [](int p) {
    volatile double x = 0;
    for (int k = 0; k < (p * 7919) % 3000; ++k) x = x + 1.0;
    if (p % 997 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  };
  std::thread other([&] {
    for (int p = 1; p <= kPasses; ++p) {
      ping.wait_for(p);
      echoed[p] = sent[p] + 1;
      work(p + 1);
      pong.publish(p);
    }
  });
  int wrong = 0;
  for (int p = 1; p <= kPasses; ++p) {
    work(p);
    sent[p] = 3 * p;
    ping.publish(p);
    pong.wait_for(p);
    wrong += echoed[p] != 3 * p + 1;
  }
  other.join();
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(ping.sleepers.load() + pong.sleepers.load(), 0);
}

}  // namespace
}  // namespace pb::dem
