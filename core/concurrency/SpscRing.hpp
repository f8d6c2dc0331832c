// SPDX-License-Identifier: Apache-2.0
#pragma once
// Bounded single-producer / single-consumer ring. One thread pushes, one pops; neither
// waits or allocates after construction. Used for GUI -> engine commands, engine -> GUI
// samples (sized so the reader never falls behind) and the engine's return queue.
#include <atomic>
#include <cstddef>
#include <utility>
#include <vector>

namespace wb::concurrency {

template <class T>
class SpscRing {
 public:
  /// Capacity is rounded up to a power of two.
  explicit SpscRing(std::size_t capacity) {
    std::size_t c = 2;
    while (c < capacity) c <<= 1;
    slots_.resize(c);
    mask_ = c - 1;
  }
  std::size_t capacity() const { return slots_.size(); }

  /// Producer: false (and nothing changes) when the ring is full.
  [[nodiscard]] bool tryPush(T v) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == slots_.size()) return false;
    slots_[head & mask_] = std::move(v);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: false when empty. The slot is left moved-from (a shared_ptr is released here,
  /// on the consumer's thread).
  [[nodiscard]] bool tryPop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = std::move(slots_[tail & mask_]);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  std::size_t size() const noexcept { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }

 private:
  std::vector<T> slots_;
  std::size_t mask_ = 0;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace wb::concurrency
