// SPDX-License-Identifier: Apache-2.0
#include "engine/Clock.hpp"

#include <cerrno>
#include <ctime>

namespace wb::engine {

std::int64_t MonotonicClock::nowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void MonotonicClock::sleepUntilNs(std::int64_t t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1000000000LL);
  ts.tv_nsec = static_cast<long>(t % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace wb::engine
