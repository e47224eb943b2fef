// SPDX-License-Identifier: MIT
// The Integrator role as a C++20 concept.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

namespace granulartriax::integrate {

/// Integrator: a kick-drift-kick scheme. `kick(store, h)` advances velocities by h [s] from the
/// forces in the store, `drift(store, dt)` advances positions by dt [s].
/// Models: velocity_verlet.
template <class T>
concept Integrator = requires(const T t, storage::particle_store& s, real h) {
  t.kick(s, h);
  t.drift(s, h);
};

} // namespace granulartriax::integrate
