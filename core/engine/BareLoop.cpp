// SPDX-License-Identifier: Apache-2.0
#include "engine/BareLoop.hpp"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <thread>
#include <vector>

#include "engine/Clock.hpp"

namespace wb::engine {

TimingStats measureBareLoop(double period, double seconds, bool realtime) {
  int oldPolicy = 0;
  sched_param oldParam{};
  pthread_getschedparam(pthread_self(), &oldPolicy, &oldParam);
  if (realtime) {
    sched_param sp{};
    sp.sched_priority = 80;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);  // silently normal when not permitted
  }
  MonotonicClock clock;
  TimingStats stats;
  const auto p = static_cast<std::int64_t>(period * 1e9);
  const auto cycles = static_cast<long>(seconds / period);
  std::int64_t next = clock.nowNs() + p;
  for (long k = 0; k < cycles; ++k) {
    clock.sleepUntilNs(next);
    stats.add(clock.nowNs() - next);
    next += p;
    const std::int64_t now = clock.nowNs();
    while (next < now) next += p;
  }
  pthread_setschedparam(pthread_self(), oldPolicy, &oldParam);
  return stats;
}

struct BusyLoad::Impl {
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
};

BusyLoad::BusyLoad(int threads) : impl_(new Impl) {
  for (int i = 0; i < threads; ++i)
    impl_->threads.emplace_back([this] {
      volatile double x = 1;
      while (!impl_->stop.load(std::memory_order_relaxed))
        for (int k = 0; k < 1000; ++k) x = x * 1.0000001 + 1e-9;
    });
}

BusyLoad::~BusyLoad() {
  impl_->stop = true;
  for (auto& t : impl_->threads) t.join();
  delete impl_;
}

}  // namespace wb::engine
