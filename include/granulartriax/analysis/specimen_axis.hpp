// SPDX-License-Identifier: MIT
// The specimen axis (vertical, parallel to z) and cylindrical coordinates about it.
#pragma once

#include <granulartriax/core/types.hpp>

#include <cmath>
#include <numbers>

namespace granulartriax::analysis {

/// The specimen's axis: the vertical line (parallel to z) through (x, y) [m]. Cylindrical
/// coordinates about it are r, the horizontal distance from the axis [m], theta, the azimuth
/// [rad] in [0, 2 pi) measured from +x towards +y, and z. e_r points horizontally away from
/// the axis, so (e_r, e_theta, e_z) is right-handed.
struct specimen_axis {
  real x = 0;  ///< [m]
  real y = 0;  ///< [m]

  /// Horizontal distance of `p` from the axis [m].
  [[nodiscard]] real radius(const vec3& p) const { return std::hypot(p.x() - x, p.y() - y); }

  /// Azimuth of `p` about the axis [rad], in [0, 2 pi); 0 on the axis.
  [[nodiscard]] real azimuth(const vec3& p) const {
    constexpr real two_pi = 2 * std::numbers::pi_v<real>;
    real t = std::atan2(p.y() - y, p.x() - x);
    if (t < 0) t += two_pi;
    return t >= two_pi ? 0 : t;  // atan2 of -0 can round to 2 pi after the shift
  }

  /// Outward horizontal unit vector e_r at `p` [-]; the zero vector for a point on the axis.
  [[nodiscard]] vec3 radial_unit(const vec3& p) const {
    const real dx = p.x() - x, dy = p.y() - y, r = std::hypot(dx, dy);
    return r > 0 ? vec3{dx / r, dy / r, 0} : vec3::Zero();
  }
};

}  // namespace granulartriax::analysis
