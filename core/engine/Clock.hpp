// SPDX-License-Identifier: Apache-2.0
#pragma once
// The engine's time source: the monotonic clock with absolute-deadline sleeps, or a virtual
// clock that jumps to each deadline (as fast as the CPU allows, deterministic).
#include <cstdint>

namespace wb::engine {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t nowNs() noexcept = 0;
  /// Sleep until the absolute time t (ns); returns at once if t has passed.
  virtual void sleepUntilNs(std::int64_t t) noexcept = 0;
  virtual bool isVirtual() const noexcept = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME).
class MonotonicClock final : public Clock {
 public:
  std::int64_t nowNs() noexcept override;
  void sleepUntilNs(std::int64_t t) noexcept override;
  bool isVirtual() const noexcept override { return false; }
};

/// Time stands still except at sleeps, which jump to the deadline.
class VirtualClock final : public Clock {
 public:
  std::int64_t nowNs() noexcept override { return now_; }
  void sleepUntilNs(std::int64_t t) noexcept override {
    if (t > now_) now_ = t;
  }
  bool isVirtual() const noexcept override { return true; }

 private:
  std::int64_t now_ = 0;
};

}  // namespace wb::engine
