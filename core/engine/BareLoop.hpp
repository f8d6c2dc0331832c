// SPDX-License-Identifier: Apache-2.0
#pragma once
// The machine's floor: a loop that does nothing but clock_nanosleep to absolute deadlines,
// measured the way the engine measures its wake latency. The jitter benchmark prints the
// engine beside it.
#include "engine/TimingStats.hpp"

namespace wb::engine {

/// Run for `seconds` at `period` (s), on the calling thread; realtime: try SCHED_FIFO first.
TimingStats measureBareLoop(double period, double seconds, bool realtime = true);

/// Threads that spin (background load for the jitter benchmark) until destroyed.
class BusyLoad {
 public:
  explicit BusyLoad(int threads);
  ~BusyLoad();
  BusyLoad(const BusyLoad&) = delete;
  BusyLoad& operator=(const BusyLoad&) = delete;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace wb::engine
