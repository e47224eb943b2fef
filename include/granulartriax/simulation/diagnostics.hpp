// SPDX-License-Identifier: MIT
// Energies and other whole-state measures of a particle store.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cstddef>

namespace granulartriax::simulation {

/// Translational plus rotational kinetic energy of the particles not flagged fixed [J].
inline real kinetic_energy(const storage::particle_store& s) {
  real e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.groups[i] & storage::group_fixed) continue;
    e += 0.5 * s.velocity(i).squaredNorm() / s.inv_mass[i];
    e += 0.5 * s.angular_velocity(i).squaredNorm() / s.inv_inertia[i];
  }
  return e;
}

/// Gravitational potential energy -sum m g.x [J] relative to the origin.
inline real gravitational_energy(const storage::particle_store& s, const vec3& gravity) {
  real e = 0;
  for (std::size_t i = 0; i < s.size(); ++i) e -= gravity.dot(s.position(i)) / s.inv_mass[i];
  return e;
}

/// Elastic energy of a Hertz contact, int F d(delta) = 8/15 E* sqrt(R*) delta^(5/2) [J].
inline real hertz_energy(real effective_youngs, real radius, real overlap) {
  return 8.0 / 15.0 * effective_youngs * std::sqrt(radius) * overlap * overlap * std::sqrt(overlap);
}

}  // namespace granulartriax::simulation
