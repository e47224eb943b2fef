// SPDX-License-Identifier: MIT
// A std::vector whose storage is aligned to a cache line (64 bytes), for SIMD-friendly SoA fields.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace granulartriax::storage {

/// Allocator returning storage aligned to `Alignment` bytes.
template <class T, std::size_t Alignment = 64>
struct aligned_allocator {
  static_assert(Alignment >= alignof(T) && (Alignment & (Alignment - 1)) == 0,
                "aligned_allocator: alignment must be a power of two no smaller than alignof(T)");
  using value_type = T;
  template <class U>
  struct rebind {
    using other = aligned_allocator<U, Alignment>;
  };
  aligned_allocator() noexcept = default;
  template <class U>
  aligned_allocator(const aligned_allocator<U, Alignment>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{Alignment}));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete (p, std::align_val_t{Alignment}); }
  template <class U>
  bool operator==(const aligned_allocator<U, Alignment>&) const noexcept {
    return true;
  }
};

/// Contiguous, cache-line aligned array of T.
template <class T>
using aligned_vector = std::vector<T, aligned_allocator<T>>;

}  // namespace granulartriax::storage
