// SPDX-License-Identifier: MIT
// Shape quality of a tetrahedron: the normalised radius ratio R / (3 r), 1 for the regular one.
#pragma once

#include <granulartriax/core/types.hpp>

#include <cmath>
#include <limits>

namespace granulartriax::strain {

/// Signed volume [m^3] of the tetrahedron (a, b, c, d): positive when (b-a, c-a, d-a) is a
/// right-handed frame.
[[nodiscard]] inline real signed_volume(const vec3& a, const vec3& b, const vec3& c, const vec3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6;
}

/// Aspect ratio of the tetrahedron (a, b, c, d) [-]: its circumradius R over three times its
/// inradius r. It is 1 for the regular tetrahedron (R = 3 r), the minimum, and grows without
/// bound for every kind of degenerate element: needles, wedges, caps and slivers (four nearly
/// co-circular points in a plane keep R finite while r -> 0). With V the volume, S the total face
/// area and e_k = p_k - a (k = 1, 2, 3):
///   r = 3 V / S,   R = | |e1|^2 (e2 x e3) + |e2|^2 (e3 x e1) + |e3|^2 (e1 x e2) | / (12 V),
///   R / (3 r) = | ... | S / (108 V^2).
/// Returns +infinity for a flat element (V = 0 in floating point). Independent of the vertex
/// order and of the orientation.
[[nodiscard]] inline real aspect_ratio(const vec3& a, const vec3& b, const vec3& c, const vec3& d) {
  const vec3 e1 = b - a, e2 = c - a, e3 = d - a;
  const real six_v = std::abs(e1.dot(e2.cross(e3)));
  if (!(six_v > 0)) return std::numeric_limits<real>::infinity();
  const vec3 num =
      e1.squaredNorm() * e2.cross(e3) + e2.squaredNorm() * e3.cross(e1) + e3.squaredNorm() * e1.cross(e2);
  // Twice the face areas: |e1 x e2|, |e2 x e3|, |e3 x e1|, |(c - b) x (d - b)|.
  const real two_s =
      e1.cross(e2).norm() + e2.cross(e3).norm() + e3.cross(e1).norm() + (c - b).cross(d - b).norm();
  // V = six_v / 6, S = two_s / 2: |num| S / (108 V^2) = |num| two_s / (6 six_v^2).
  const real ratio = num.norm() * two_s / (6 * six_v * six_v);
  return std::isfinite(ratio) ? ratio : std::numeric_limits<real>::infinity();
}

}  // namespace granulartriax::strain
