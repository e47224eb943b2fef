// SPDX-License-Identifier: MIT
// Packing (solid volume) fraction of spheres inside a cylindrical region, by point sampling.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace granulartriax::analysis {

/// A vertical cylinder r <= radius around (centre_x, centre_y), z_min <= z <= z_max [m].
struct cylinder_region {
  real centre_x = 0, centre_y = 0, radius = 0, z_min = 0, z_max = 0;
};

/// Fraction of the region's volume inside some sphere, sampled on a regular lattice of points
/// with spacing `resolution` [m] (the error falls as the lattice is refined; 1/20 of the smallest
/// diameter gives about 3 significant digits). Throws config_error on an empty region.
inline real packing_fraction(const storage::particle_store& s, const cylinder_region& r, real resolution) {
  if (!(r.radius > 0 && r.z_max > r.z_min && resolution > 0))
    throw config_error("granulartriax::packing_fraction: empty region or non-positive resolution");
  real rmax = 0;
  for (real x : s.radius) rmax = std::max(rmax, x);
  const real h = 2 * rmax;  // bins of one largest diameter: a point looks at 27 bins
  auto key = [](std::int64_t a, std::int64_t b, std::int64_t c) {
    return (a * 73856093) ^ (b * 19349663) ^ (c * 83492791);
  };
  std::unordered_multimap<std::int64_t, std::size_t> bins;
  auto bin = [&](real v) { return static_cast<std::int64_t>(std::floor(v / h)); };
  for (std::size_t i = 0; i < s.size(); ++i)
    bins.emplace(key(bin(s.position.x[i]), bin(s.position.y[i]), bin(s.position.z[i])), i);
  std::size_t inside = 0, total = 0;
  for (real z = r.z_min + 0.5 * resolution; z < r.z_max; z += resolution)
    for (real y = r.centre_y - r.radius; y <= r.centre_y + r.radius; y += resolution)
      for (real x = r.centre_x - r.radius; x <= r.centre_x + r.radius; x += resolution) {
        const real dx = x - r.centre_x, dy = y - r.centre_y;
        if (dx * dx + dy * dy > r.radius * r.radius) continue;
        ++total;
        const std::int64_t bx = bin(x), by = bin(y), bz = bin(z);
        bool hit = false;
        for (std::int64_t a = bx - 1; a <= bx + 1 && !hit; ++a)
          for (std::int64_t b = by - 1; b <= by + 1 && !hit; ++b)
            for (std::int64_t c = bz - 1; c <= bz + 1 && !hit; ++c) {
              auto [lo, hi] = bins.equal_range(key(a, b, c));
              for (auto it = lo; it != hi && !hit; ++it) {
                const std::size_t i = it->second;
                const vec3 d = vec3(x, y, z) - s.position(i);
                hit = d.squaredNorm() <= s.radius[i] * s.radius[i];
              }
            }
        if (hit) ++inside;
      }
  if (total == 0) throw config_error("granulartriax::packing_fraction: the region holds no sample point");
  return static_cast<real>(inside) / static_cast<real>(total);
}

}  // namespace granulartriax::analysis
