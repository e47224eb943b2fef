// SPDX-License-Identifier: MIT
// The radial extent and the smallest grain of a specimen, which a membrane must respect.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace granulartriax::membrane {

/// What a membrane needs to know of the specimen it encloses.
struct specimen_extent {
  std::size_t particles = 0;   ///< grains measured (0: no specimen)
  real outer_radius = 0;       ///< max over grains of (distance from the axis + radius) [m]
  particle_id outermost = -1;  ///< id of the grain reaching outer_radius
  real smallest_radius = std::numeric_limits<real>::infinity();  ///< [m]
  particle_id smallest = -1;                                     ///< id of the smallest grain
};

/// Measures the particles of `s` that carry none of the flags `exclude` (by default: every
/// particle that is not part of a membrane) about the vertical axis through (cx, cy) [m].
[[nodiscard]] inline specimen_extent measure_specimen(const storage::particle_store& s, real cx = 0,
                                                      real cy = 0,
                                                      std::uint32_t exclude = storage::group_membrane) {
  specimen_extent e;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.groups[k] & exclude) continue;
    ++e.particles;
    const real r = std::hypot(s.position.x[k] - cx, s.position.y[k] - cy) + s.radius[k];
    if (r > e.outer_radius) {
      e.outer_radius = r;
      e.outermost = s.id[k];
    }
    if (s.radius[k] < e.smallest_radius) {
      e.smallest_radius = s.radius[k];
      e.smallest = s.id[k];
    }
  }
  return e;
}

}  // namespace granulartriax::membrane
