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
  /// Half kick by h = dt/2 of particles [begin, end) from the forces and torques in the store.
  /// Each particle's update reads and writes that particle only: the simulation calls it on
  /// blocks from several threads, a chunk at a time, with the same arithmetic per particle.
  void kick(storage::particle_store& s, real h, std::size_t begin, std::size_t end) const {
    real* vx = s.velocity.x.data(); real* vy = s.velocity.y.data(); real* vz = s.velocity.z.data();
    real* wx = s.angular_velocity.x.data(); real* wy = s.angular_velocity.y.data(); real* wz = s.angular_velocity.z.data();
    const real* fx = s.force.x.data(); const real* fy = s.force.y.data(); const real* fz = s.force.z.data();
    const real* tx = s.torque.x.data(); const real* ty = s.torque.y.data(); const real* tz = s.torque.z.data();
    const real* roll = s.rolling_torque.data();
    const real* im = s.inv_mass.data();
    const real* ii = s.inv_inertia.data();
    const std::uint32_t* g = s.groups.data();
    // Translation first: a loop without a square root, which the compiler vectorises.
    for (std::size_t i = begin; i < end; ++i) {
      const bool fixed = g[i] & storage::group_fixed;
      const real k = h * im[i];
      vx[i] = fixed ? vx[i] : vx[i] + k * fx[i];
      vy[i] = fixed ? vy[i] : vy[i] + k * fy[i];
      vz[i] = fixed ? vz[i] : vz[i] + k * fz[i];
    }
    for (std::size_t i = begin; i < end; ++i) {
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

  /// Drift of particles [begin, end): x += dt v (fixed ones with their prescribed velocity).
  void drift(storage::particle_store& s, real dt, std::size_t begin, std::size_t end) const {
    real* x = s.position.x.data(); real* y = s.position.y.data(); real* z = s.position.z.data();
    const real* vx = s.velocity.x.data(); const real* vy = s.velocity.y.data(); const real* vz = s.velocity.z.data();
    for (std::size_t i = begin; i < end; ++i) {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
    }
  }

  /// The whole store.
  void kick(storage::particle_store& s, real h) const { kick(s, h, 0, s.size()); }
  void drift(storage::particle_store& s, real dt) const { drift(s, dt, 0, s.size()); }
};

} // namespace granulartriax::integrate
