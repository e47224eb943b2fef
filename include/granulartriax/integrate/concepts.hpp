// SPDX-License-Identifier: MIT
// The Integrator role as a C++20 concept.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

namespace granulartriax::integrate {

/// Integrator: a kick-drift-kick scheme. `kick(store, h, threads)` advances velocities by h [s]
/// from the forces in the store, `drift(store, dt, threads)` advances positions by dt [s]; both
/// on at most `threads` OpenMP threads (the simulation's own count, so that a simulation told to
/// use one thread uses one).
/// Models: velocity_verlet.
template <class T>
concept Integrator = requires(const T t, storage::particle_store& s, real h, int threads) {
  t.kick(s, h, threads);
  t.drift(s, h, threads);
};

} // namespace granulartriax::integrate
