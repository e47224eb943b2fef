// SPDX-License-Identifier: MIT
// Velocity Verlet for translation and rotation of spheres, with the constant-torque rolling
// friction applied so that it never reverses a spin (paper eq. 5).
#pragma once

#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/integrate/concepts.hpp>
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
    kick(s, h, begin, end,
         {s.force.x.data() + begin, s.force.y.data() + begin, s.force.z.data() + begin,
          s.torque.x.data() + begin, s.torque.y.data() + begin, s.torque.z.data() + begin,
          s.rolling_torque.data() + begin});
  }

  /// The same half kick from loads kept apart from the store: element k of `loads` belongs to
  /// particle begin + k (integrate::load_columns).
  void kick(storage::particle_store& s, real h, std::size_t begin, std::size_t end,
            const load_columns& loads) const {
    real* vx = s.velocity.x.data();
    real* vy = s.velocity.y.data();
    real* vz = s.velocity.z.data();
    real* wx = s.angular_velocity.x.data();
    real* wy = s.angular_velocity.y.data();
    real* wz = s.angular_velocity.z.data();
    // Particle i's loads are element i - begin of the columns.
    const real* fx = loads.fx;
    const real* fy = loads.fy;
    const real* fz = loads.fz;
    const real* tx = loads.tx;
    const real* ty = loads.ty;
    const real* tz = loads.tz;
    const real* roll = loads.rolling;
    const real* im = s.inv_mass.data();
    const real* ii = s.inv_inertia.data();
    const std::uint32_t* g = s.groups.data();
    // Lane_width particles at a time, with selects where the scalar code below branches, then
    // the rest one at a time with the same operations: without fused multiply-adds the two give
    // the same bits. (GCC 12 does not vectorise these loops itself: the selects on `fixed`, and
    // the square root, which may set errno.)
    std::size_t i = begin;
    if constexpr (lane_width > 1) {
      namespace stdx = std::experimental;
      const lane hl(h), zero(0), one(1);
      const auto ld = [](const real* p) { return lane(p, stdx::element_aligned); };
      const auto st = [](const lane3& v, real* x, real* y, real* z) {
        v.x.copy_to(x, stdx::element_aligned);
        v.y.copy_to(y, stdx::element_aligned);
        v.z.copy_to(z, stdx::element_aligned);
      };
      for (; i + lane_width <= end; i += lane_width) {
        const lane_mask fixed =
            lane([&](auto l) { return (g[i + l] & storage::group_fixed) ? real(1) : real(0); }) != zero;
        // Translation.
        const lane k = hl * ld(im + i);
        const lane3 v_old{ld(vx + i), ld(vy + i), ld(vz + i)};
        lane3 v{v_old.x + k * ld(fx + (i - begin)), v_old.y + k * ld(fy + (i - begin)),
                v_old.z + k * ld(fz + (i - begin))};
        assign_where(fixed, v, v_old);
        st(v, vx + i, vy + i, vz + i);
        // Rotation; rolling friction, |tau| along -omega_hat, reduces |omega| by h |tau| / I,
        // never below 0 (the square root and division run on every lane).
        const lane inv_i = ld(ii + i), r = ld(roll + (i - begin));
        const lane3 w_old{ld(wx + i), ld(wy + i), ld(wz + i)};
        const lane3 a{w_old.x + hl * ld(tx + (i - begin)) * inv_i,
                      w_old.y + hl * ld(ty + (i - begin)) * inv_i,
                      w_old.z + hl * ld(tz + (i - begin)) * inv_i};
        const lane w = stdx::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
        // select(0 < x, x, 0) is the tail's std::max<real>(0, x), NaN included (an infinite
        // torque on a zero inverse inertia gives 0); stdx::max promises nothing on NaN.
        const lane slowed = w - hl * r * inv_i;
        const lane reduced = select(zero < slowed, slowed, zero) / w;
        lane3 spin = a * select(r > zero && w > zero, reduced, one);
        assign_where(fixed, spin, w_old);
        st(spin, wx + i, wy + i, wz + i);
      }
    }
    for (; i < end; ++i) {
      if (g[i] & storage::group_fixed) continue;
      const real k = h * im[i];
      vx[i] = vx[i] + k * fx[i - begin];
      vy[i] = vy[i] + k * fy[i - begin];
      vz[i] = vz[i] + k * fz[i - begin];
      const real ax = wx[i] + h * tx[i - begin] * ii[i];
      const real ay = wy[i] + h * ty[i - begin] * ii[i];
      const real az = wz[i] + h * tz[i - begin] * ii[i];
      // Rolling friction, |tau| along -omega_hat: reduces |omega| by h |tau| / I, never below 0.
      const real w = std::sqrt(ax * ax + ay * ay + az * az);
      const real scale =
          roll[i - begin] > 0 && w > 0 ? std::max<real>(0, w - h * roll[i - begin] * ii[i]) / w : real(1);
      wx[i] = ax * scale;
      wy[i] = ay * scale;
      wz[i] = az * scale;
    }
  }

  /// Drift of particles [begin, end): x += dt v (fixed ones with their prescribed velocity).
  void drift(storage::particle_store& s, real dt, std::size_t begin, std::size_t end) const {
    real* x = s.position.x.data();
    real* y = s.position.y.data();
    real* z = s.position.z.data();
    const real* vx = s.velocity.x.data();
    const real* vy = s.velocity.y.data();
    const real* vz = s.velocity.z.data();
    std::size_t i = begin;
    if constexpr (lane_width > 1) {
      namespace stdx = std::experimental;
      const lane dtl(dt);
      for (; i + lane_width <= end; i += lane_width) {
        (lane(x + i, stdx::element_aligned) + dtl * lane(vx + i, stdx::element_aligned))
            .copy_to(x + i, stdx::element_aligned);
        (lane(y + i, stdx::element_aligned) + dtl * lane(vy + i, stdx::element_aligned))
            .copy_to(y + i, stdx::element_aligned);
        (lane(z + i, stdx::element_aligned) + dtl * lane(vz + i, stdx::element_aligned))
            .copy_to(z + i, stdx::element_aligned);
      }
    }
    for (; i < end; ++i) {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
    }
  }

  /// The whole store.
  void kick(storage::particle_store& s, real h) const { kick(s, h, 0, s.size()); }
  void drift(storage::particle_store& s, real dt) const { drift(s, dt, 0, s.size()); }
};

}  // namespace granulartriax::integrate
