// SPDX-License-Identifier: MIT
// The scalar counterparts of core/lanes.hpp's operations, so that a sub-model written once as a
// template on its value type (real and vec3, or lane and lane3) is its own scalar and lane form.
#pragma once

#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>

namespace granulartriax {

/// a . b summed x, y, z left to right, as dot() of lane3 does (written out, not Eigen's dot, whose
/// association depends on how Eigen vectorises a 3-vector).
[[nodiscard, gnu::always_inline]] inline real dot(const vec3& a, const vec3& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

/// Whether the condition holds (in any lane, for a lane_mask).
[[nodiscard, gnu::always_inline]] inline bool any_of(bool m) { return m; }
[[nodiscard, gnu::always_inline]] inline bool any_of(const lane_mask& m) {
  return std::experimental::any_of(m);
}

/// `a` where `m` holds, `b` elsewhere.
[[nodiscard, gnu::always_inline]] inline real select(bool m, real a, real b) { return m ? a : b; }
[[nodiscard, gnu::always_inline]] inline vec3 select(bool m, const vec3& a, const vec3& b) {
  return m ? a : b;
}
[[nodiscard, gnu::always_inline]] inline lane3 select(const lane_mask& m, const lane3& a, const lane3& b) {
  lane3 r = b;
  assign_where(m, r, a);
  return r;
}

/// |x|, with -x for x < 0 and x itself otherwise (so +0 and -0 keep their sign in both forms).
[[nodiscard, gnu::always_inline]] inline real magnitude(real x) { return x < 0 ? -x : x; }
[[nodiscard, gnu::always_inline]] inline lane magnitude(const lane& x) { return select(x < 0, -x, x); }

}  // namespace granulartriax
