// SPDX-License-Identifier: MIT
// Velocity Verlet for translation and rotation of spheres, with the constant-torque rolling
// friction applied so that it never reverses a spin (paper eq. 5).
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace granulartriax::integrate {

/// Velocity Verlet (kick-drift-kick): v += h F/m, w += h T/I; x += dt v; forces; kick again.
/// Symplectic and second order for conservative forces. Velocity-dependent forces see the
/// half-step velocity, as in LIGGGHTS and LAMMPS. Particles flagged group_fixed are not kicked:
/// they move with their prescribed velocity.
struct velocity_verlet {
  /// Below this many particles the loops run on one thread: a parallel region costs more. On
  /// this 2-core machine kick, drift, kick on 2 threads took 15 ns per particle against 12.5 on
  /// one at 2,000 particles, and 8.8 against 10.3 at 5,000 (bench/README.md, 16 Dec 2026).
  static constexpr std::size_t parallel_threshold = 4096;

  /// Half kick by h = dt/2 from the forces and torques in the store, on `threads` threads (the
  /// simulation's count; one below parallel_threshold particles). Each particle's arithmetic
  /// is the same on any number of threads.
  void kick(storage::particle_store& s, real h, [[maybe_unused]] int threads = 1) const {
    const std::size_t n = s.size();
    real* vx = s.velocity.x.data(); real* vy = s.velocity.y.data(); real* vz = s.velocity.z.data();
    real* wx = s.angular_velocity.x.data(); real* wy = s.angular_velocity.y.data(); real* wz = s.angular_velocity.z.data();
    const real* fx = s.force.x.data(); const real* fy = s.force.y.data(); const real* fz = s.force.z.data();
    const real* tx = s.torque.x.data(); const real* ty = s.torque.y.data(); const real* tz = s.torque.z.data();
    const real* roll = s.rolling_torque.data();
    const real* im = s.inv_mass.data();
    const real* ii = s.inv_inertia.data();
    const std::uint32_t* g = s.groups.data();
    // Translation first: a loop without a square root, which the compiler vectorises.
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i) {
      const bool fixed = g[i] & storage::group_fixed;
      const real k = h * im[i];
      vx[i] = fixed ? vx[i] : vx[i] + k * fx[i];
      vy[i] = fixed ? vy[i] : vy[i] + k * fy[i];
      vz[i] = fixed ? vz[i] : vz[i] + k * fz[i];
    }
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i) {
      if (g[i] & storage::group_fixed) continue;
      real ax = wx[i] + h * tx[i] * ii[i];
      real ay = wy[i] + h * ty[i] * ii[i];
      real az = wz[i] + h * tz[i] * ii[i];
      // Rolling friction, |tau| along -omega_hat: reduces |omega| by h |tau| / I, never below 0.
      if (roll[i] > 0) {
        const real w = std::sqrt(ax * ax + ay * ay + az * az);
        if (w > 0) {
          const real scale = std::max<real>(0, w - h * roll[i] * ii[i]) / w;
          ax *= scale; ay *= scale; az *= scale;
        }
      }
      wx[i] = ax; wy[i] = ay; wz[i] = az;
    }
  }

  /// Drift: x += dt v for every particle (fixed ones with their prescribed velocity), on
  /// `threads` threads as kick().
  void drift(storage::particle_store& s, real dt, [[maybe_unused]] int threads = 1) const {
    const std::size_t n = s.size();
    real* x = s.position.x.data(); real* y = s.position.y.data(); real* z = s.position.z.data();
    const real* vx = s.velocity.x.data(); const real* vy = s.velocity.y.data(); const real* vz = s.velocity.z.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1 && n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
    }
  }
};

} // namespace granulartriax::integrate
