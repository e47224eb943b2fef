// SPDX-License-Identifier: MIT
// A packing whose solid fraction in a cylinder is known exactly: spheres on a body-centred cubic
// lattice, only those wholly inside or wholly outside the cylinder kept.
#pragma once

#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <numbers>
#include <utility>

namespace granulartriax::test {

/// Spheres on a body-centred cubic lattice of cube 2 mm filling +-12 mm, radius 0.9 mm at the
/// corners and 0.6 mm at the centres (none touch: corner to centre is sqrt(3) mm), kept where they
/// lie wholly inside or wholly outside the cylinder `c`: then the solid fraction of `c` is exactly
/// the volume of those inside over its own. Returns the store and that exact fraction.
inline std::pair<storage::particle_store, real> whole_spheres(const analysis::cylinder_region& c) {
  material::material_table t;
  t.add({"glass", 70e9, 0.22, 2500});
  storage::particle_store s;
  real inside = 0;
  const real a = 2e-3;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k)
        for (const auto& [offset, r] :
             {std::pair{vec3(0, 0, 0), 0.9e-3}, std::pair{vec3(0.5, 0.5, 0.5), 0.6e-3}}) {
          const vec3 x = a * (vec3(i, j, k) + offset);
          const real rho = std::hypot(x.x() - c.centre_x, x.y() - c.centre_y);
          const bool in = rho + r <= c.radius && x.z() - r >= c.z_min && x.z() + r <= c.z_max;
          const bool out = rho - r >= c.radius || x.z() + r <= c.z_min || x.z() - r >= c.z_max;
          if (!in && !out) continue;
          s.add({.position = x, .radius = r}, t);
          if (in) inside += 4.0 / 3.0 * std::numbers::pi * r * r * r;
        }
  return {std::move(s), inside / (std::numbers::pi * c.radius * c.radius * (c.z_max - c.z_min))};
}

}  // namespace granulartriax::test
