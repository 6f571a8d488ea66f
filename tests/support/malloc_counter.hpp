#pragma once
// Counting allocator for the no-allocation tests. Include it in exactly ONE source file of a test
// binary: it interposes the process's malloc, calloc, realloc, posix_memalign and aligned_alloc
// (glibc's __libc_* behind them), so every heap allocation counts — Eigen's inside the compiled
// libraries, std::vector, operator new — while g_counting is set.
//
// Under AddressSanitizer or ThreadSanitizer the sanitizer owns malloc and interposing it breaks
// the sanitizer's start-up: DUET_COUNT_MALLOC is then 0, nothing is interposed, and the tests keep
// only Eigen's own guard (EIGEN_RUNTIME_NO_MALLOC).

#include <atomic>
#include <cstddef>

namespace duet::test {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};
}  // namespace duet::test

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DUET_COUNT_MALLOC 0
#else
#define DUET_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);

namespace duet::test {
inline void count_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace duet::test

extern "C" void* malloc(std::size_t n) {
  duet::test::count_allocation();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  duet::test::count_allocation();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  duet::test::count_allocation();
  return __libc_realloc(p, n);
}
extern "C" int posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  duet::test::count_allocation();
  *p = __libc_memalign(alignment, n);
  return *p ? 0 : 12;  // ENOMEM
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t n) {
  duet::test::count_allocation();
  return __libc_memalign(alignment, n);
}
#endif
