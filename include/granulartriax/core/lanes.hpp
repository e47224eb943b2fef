// SPDX-License-Identifier: MIT
// Lanes: one value per SIMD lane, so that a kernel evaluates several contacts at once
// (std::experimental::simd of GCC's libstdc++, the Parallelism TS 2; header-only).
#pragma once

#include <granulartriax/core/types.hpp>

#include <experimental/simd>

#include <cstddef>
#include <type_traits>

namespace granulartriax {

/// `real` in every lane of the widest vector of the target: 8 with AVX-512, 4 with AVX2, 2 with
/// SSE2 (the test preset's codegen). Each lane performs the same IEEE operations, in the same
/// order, as the scalar code it mirrors, so without fused multiply-adds (builds without
/// -march=native) the lanes give the scalar results bit for bit.
using lane = std::experimental::native_simd<real>;
/// One truth value per lane.
using lane_mask = lane::mask_type;
/// Lanes per vector.
inline constexpr std::size_t lane_width = lane::size();

/// A 3-vector with one vector per component: lane l of x, y, z is the 3-vector of lane l.
struct lane3 {
  lane x, y, z;
};

/// Loads lane_width reals from `data`, aligned to the vector's alignment (alignof(lane)).
[[nodiscard, gnu::always_inline]] inline lane load_lanes(const real* data) {
  return lane(data, std::experimental::vector_aligned);
}
/// Stores `v` to lane_width reals at `data`, aligned to alignof(lane).
[[gnu::always_inline]] inline void store_lanes(const lane& v, real* data) {
  v.copy_to(data, std::experimental::vector_aligned);
}

// Component-wise arithmetic in the order of Eigen's fixed-size 3-vectors (x*x' + y*y' + z*z' for
// a dot product, left to right), so that each lane rounds as the scalar code does.
[[nodiscard, gnu::always_inline]] inline lane dot(const lane3& a, const lane3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[nodiscard, gnu::always_inline]] inline lane3 cross(const lane3& a, const lane3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[nodiscard, gnu::always_inline]] inline lane3 operator+(const lane3& a, const lane3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[nodiscard, gnu::always_inline]] inline lane3 operator-(const lane3& a, const lane3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
/// s a (Eigen's scalar * vector).
[[nodiscard, gnu::always_inline]] inline lane3 operator*(const lane& s, const lane3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
/// a s (Eigen's vector * scalar, and `a *= s`).
[[nodiscard, gnu::always_inline]] inline lane3 operator*(const lane3& a, const lane& s) {
  return {a.x * s, a.y * s, a.z * s};
}
/// Sets the lanes of `to` where `m` holds to those of `from`.
[[gnu::always_inline]] inline void assign_where(const lane_mask& m, lane3& to, const lane3& from) {
  std::experimental::where(m, to.x) = from.x;
  std::experimental::where(m, to.y) = from.y;
  std::experimental::where(m, to.z) = from.z;
}
/// `a` where `m` holds, `b` elsewhere.
[[nodiscard, gnu::always_inline]] inline lane select(const lane_mask& m, const lane& a, const lane& b) {
  lane r = b;
  std::experimental::where(m, r) = a;
  return r;
}

/// The largest |p_i - q_i|^2 over i in [begin, end) (0 for an empty range), with p_i = (x, y,
/// z)[i] and q_i = (x0, y0, z0)[i], or q_i = 0 when x0 is null: lane_width at a time, then one at
/// a time, each square summed x, y, z as the scalar code sums it. For the largest speed of a
/// range of particles, or its largest move since some positions.
[[nodiscard]] inline real largest_norm2(const real* x, const real* y, const real* z, const real* x0,
                                        const real* y0, const real* z0, std::size_t begin, std::size_t end) {
  namespace stdx = std::experimental;
  const auto sweep = [&](auto from) {
    const auto ld = [](const real* p, std::size_t i) { return lane(p + i, stdx::element_aligned); };
    real largest = 0;
    std::size_t i = begin;
    if constexpr (lane_width > 1) {
      lane m(0);
      for (; i + lane_width <= end; i += lane_width) {
        lane dx = ld(x, i), dy = ld(y, i), dz = ld(z, i);
        if constexpr (decltype(from)::value) {
          dx = dx - ld(x0, i);
          dy = dy - ld(y0, i);
          dz = dz - ld(z0, i);
        }
        m = stdx::max(m, dx * dx + dy * dy + dz * dz);
      }
      largest = stdx::hmax(m);
    }
    for (; i < end; ++i) {
      real dx = x[i], dy = y[i], dz = z[i];
      if constexpr (decltype(from)::value) {
        dx = dx - x0[i];
        dy = dy - y0[i];
        dz = dz - z0[i];
      }
      const real d2 = dx * dx + dy * dy + dz * dz;
      largest = d2 > largest ? d2 : largest;
    }
    return largest;
  };
  return x0 ? sweep(std::true_type{}) : sweep(std::false_type{});
}

}  // namespace granulartriax
