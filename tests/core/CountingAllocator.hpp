// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replaces the global operator new to count heap allocations, so a test can prove a call
// allocates nothing. Include in exactly one file of a test executable.
#include <atomic>
#include <cstdlib>
#include <new>

// GCC 12 flags free() on memory from this very operator new as mismatched (it does not see
// the replacement); the pairing is right.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace wb::test {
inline std::atomic<long> g_allocations{0};
inline long allocations() { return g_allocations.load(); }
}  // namespace wb::test

void* operator new(std::size_t n) {
  ++wb::test::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace wb::test {
/// The counter itself works: one new, one count (volatile, so the pair is not elided).
inline bool counterCounts() {
  const long before = allocations();
  static int* volatile keep = nullptr;
  keep = new int(1);
  delete keep;
  return allocations() - before == 1;
}
}  // namespace wb::test
