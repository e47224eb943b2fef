// SPDX-License-Identifier: MIT
// The Integrator role as a C++20 concept.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cstddef>

namespace granulartriax::integrate {

/// Integrator: a kick-drift-kick scheme over a range of particles. `kick(store, h, begin, end)`
/// advances the velocities of particles [begin, end) by h [s] from the forces in the store,
/// `drift(store, dt, begin, end)` their positions by dt [s]. A particle's update may read and
/// write that particle only: the simulation runs the ranges on its own threads (blocks of the
/// store) and a chunk at a time, so that the drift finds the velocities the kick just wrote in
/// cache.
/// Models: velocity_verlet.
template <class T>
concept Integrator = requires(const T t, storage::particle_store& s, real h, std::size_t begin,
                              std::size_t end) {
  t.kick(s, h, begin, end);
  t.drift(s, h, begin, end);
};

/// Forces [N], torques [N m] and rolling-torque magnitudes [N m] of a range of particles kept
/// apart from the store: element k belongs to the range's k-th particle.
struct load_columns {
  const real *fx, *fy, *fz, *tx, *ty, *tz, *rolling;
};

/// An Integrator that can also kick from loads kept apart from the store,
/// `kick(store, h, begin, end, columns)`, with the same bits as from the same values in the
/// store. A simulation inside run() then finishes a step without writing forces into the store
/// that nobody reads before the next step overwrites them.
/// Models: velocity_verlet.
template <class T>
concept ColumnKickIntegrator = Integrator<T> &&
    requires(const T t, storage::particle_store& s, real h, std::size_t i, const load_columns& c) {
  t.kick(s, h, i, i, c);
};

}  // namespace granulartriax::integrate
