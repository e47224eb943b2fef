// SPDX-License-Identifier: MIT
// Replaces every form of global operator new and delete with malloc/free-based ones that count
// allocations while `granulartriax::test::counting_allocations` is true. Include it in exactly
// one translation unit of a test executable. All forms are replaced so that memory is always
// released by the family that allocated it (AddressSanitizer checks this).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace granulartriax::test {
inline std::atomic<long> allocations{0};
inline std::atomic<bool> counting_allocations{false};

inline void* counted_malloc(std::size_t n, std::size_t alignment) {
  if (counting_allocations) ++allocations;
  if (n == 0) n = 1;
  void* p = alignment <= alignof(std::max_align_t)
                ? std::malloc(n)
                : std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
  return p;
}
}  // namespace granulartriax::test

// ThreadSanitizer's runtime defines operator new and delete itself (no replacement links):
// there the counter stays at zero, and the allocation tests are left out of the tsan preset.
#if defined(__SANITIZE_THREAD__)
#define GRANULARTRIAX_TEST_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define GRANULARTRIAX_TEST_THREAD_SANITIZER 1
#endif
#endif

#ifndef GRANULARTRIAX_TEST_THREAD_SANITIZER
// The replacements pair malloc with free on purpose; GCC cannot see that both are replaced.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  if (void* p = granulartriax::test::counted_malloc(n, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = granulartriax::test::counted_malloc(n, static_cast<std::size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return ::operator new(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return granulartriax::test::counted_malloc(n, 0);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return granulartriax::test::counted_malloc(n, 0);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return granulartriax::test::counted_malloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return granulartriax::test::counted_malloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif
