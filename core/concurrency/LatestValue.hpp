// SPDX-License-Identifier: Apache-2.0
#pragma once
// Latest-value buffer (triple buffer): one writer publishes, one reader takes the freshest
// value. Neither side ever waits for the other, nothing allocates after construction, and
// a slow reader simply skips values. Used for the arm state (engine -> GUI).
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace wb::concurrency {

template <class T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue holds plain data");

 public:
  /// Writer side: copy `v` in and make it the freshest value.
  void publish(const T& v) noexcept {
    slots_[back_] = v;
    const std::uint8_t prev = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
  }
  /// Reader side: true and the freshest value in `out` if one arrived since the last read.
  bool read(T& out) noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;                // writer's slot
  std::atomic<std::uint8_t> middle_{1};  // exchanged slot (+ fresh flag)
  std::uint8_t front_ = 2;               // reader's slot
};

}  // namespace wb::concurrency
