// SPDX-License-Identifier: Apache-2.0
#pragma once
// Counts heap allocations so a test can prove a call allocates nothing. Include in exactly
// one file of a test executable.
//
// Two nets, because Eigen's dynamic matrices allocate through malloc (aligned_malloc), not
// operator new:
//  - in a normal build the C allocator itself (malloc, calloc, realloc, posix_memalign,
//    aligned_alloc, memalign) is replaced by counting wrappers around glibc's own entry
//    points, so every allocation of the process is seen, operator new's included (libstdc++'s
//    operator new calls malloc);
//  - under a sanitizer, which owns malloc, operator new is counted instead, and Eigen's own
//    check (EIGEN_RUNTIME_NO_MALLOC, which cmake/WbSanitize.cmake defines for the whole
//    sanitizer build and whose assertions it keeps) aborts on any Eigen allocation inside
//    a measured region.
// AllocationCheck marks a measured region; counterCounts() proves both nets see what they
// must (a VectorXd, a new, a malloc).
#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define WB_TEST_COUNTS_MALLOC 0
#else
#define WB_TEST_COUNTS_MALLOC 1
#endif

namespace wb::test {
inline std::atomic<long> g_allocations{0};
inline long allocations() { return g_allocations.load(std::memory_order_relaxed); }
/// True when every C allocation is counted (a normal build), false under a sanitizer.
constexpr bool countsMalloc() { return WB_TEST_COUNTS_MALLOC != 0; }

/// A measured region: counts what is allocated from construction to count(), and forbids
/// Eigen allocations meanwhile (an abort naming Eigen's check where assertions are on).
class AllocationCheck {
 public:
  AllocationCheck() : before_(allocations()) { allowEigen(false); }
  ~AllocationCheck() { allowEigen(true); }
  AllocationCheck(const AllocationCheck&) = delete;
  AllocationCheck& operator=(const AllocationCheck&) = delete;
  long count() const { return allocations() - before_; }

 private:
  static void allowEigen([[maybe_unused]] bool allowed) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(allowed);
#endif
  }
  long before_;
};
}  // namespace wb::test

#if WB_TEST_COUNTS_MALLOC
// glibc's own allocator entry points, which its malloc is an alias of.
extern "C" {
void* __libc_malloc(std::size_t);
void __libc_free(void*);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) noexcept {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void free(void* p) noexcept { __libc_free(p); }
void* calloc(std::size_t n, std::size_t size) noexcept {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#else
// GCC 12 flags free() on memory from this very operator new as mismatched (it does not see
// the replacement); the pairing is right.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  wb::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace wb::test {
/// The counter works: a new is seen, and (when malloc is counted) a malloc and a VectorXd.
/// The pointers are volatile so the compiler cannot elide the pairs.
inline bool counterCounts() {
  static int* volatile keepInt = nullptr;
  static void* volatile keepRaw = nullptr;
  long before = allocations();
  keepInt = new int(1);
  delete keepInt;
  if (allocations() - before < 1) return false;
  if (!countsMalloc()) return true;
  before = allocations();
  keepRaw = std::malloc(24);
  std::free(keepRaw);
  if (allocations() - before != 1) return false;
  before = allocations();
  {
    Eigen::VectorXd v(64);
    keepRaw = v.data();
  }
  return allocations() - before == 1;
}
}  // namespace wb::test
