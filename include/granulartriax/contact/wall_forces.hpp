// SPDX-License-Identifier: MIT
// The wall kernels: contacts of particles with a plane or a vertical cylinder, one at a time or
// lane_width at a time, with the reaction each wall receives.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_batch.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/kernel_loads.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/contact/pair_geometry.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/material/material_table.hpp>

#include <cmath>
#include <cstddef>
#include <type_traits>

namespace granulartriax::contact {

/// The geometry of the contact of particle `p` with a wall, given the wall's normal at the
/// contact (from the wall to the particle), the overlap [m] and the wall's velocity at the contact
/// point [m/s]; sets `v_rel`, the particle's velocity relative to the wall there.
template <class Particle>
inline contact_geometry wall_geometry(const Particle& p, const vec3& normal, real overlap,
                                      const vec3& wall_velocity, vec3& v_rel) {
  contact_geometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.radius = p.radius;
  g.mass = 1 / p.inv_mass;
  g.lever_i = p.radius - 0.5 * overlap;
  g.lever_j = 0;
  v_rel = p.velocity - g.lever_i * p.angular_velocity.cross(normal) - wall_velocity;
  return g;
}

/// Adds the law's result `r` for the contact `g` of particle i with a wall: the particle's force,
/// torque and rolling torque to `out`, the reaction to `load` (torque about `reference`, and the
/// magnitude of the normal force to load.normal_force, the radial load of a cylinder).
template <class Particle>
inline void add_wall_contact(const Particle& p, std::size_t i, const contact_geometry& g, const vec3& force,
                             const vec3& torque, real rolling, const vec3& reference, kernel_load& out,
                             geometry::wall_load& load, kernel_stats& stats) {
  out.force += force;
  out.torque += torque;
  out.rolling += rolling;
  const vec3 point = contact_point(p.position, g);
  load.force -= force;
  load.torque -= (point - reference).cross(force);
  load.normal_force += std::abs(force.dot(g.normal));
  ++load.contacts;
  stats.record(g.overlap, p.radius, static_cast<index_t>(i), static_cast<index_t>(-1));
}

/// The store slots [first, last) as a range of indices (std::views::iota, which clang 14 cannot
/// use with GCC 12's library).
struct slot_range {
  struct iterator {
    std::size_t slot;
    std::size_t operator*() const { return slot; }
    iterator& operator++() {
      ++slot;
      return *this;
    }
    bool operator!=(const iterator& o) const { return slot != o.slot; }
  };
  std::size_t first, last;
  [[nodiscard]] iterator begin() const { return {first}; }
  [[nodiscard]] iterator end() const { return {last}; }
};

/// Contacts of the particles `particles` (store slots, ascending) with one wall of material
/// `wall_material`. `touch(i, normal, overlap, wall_velocity)` says whether particle i touches
/// it and, if so, sets the wall's normal at the contact (towards the particle), the overlap [m]
/// and the wall's velocity there [m/s]. `history` holds Law::history_size reals per particle; a
/// particle of `particles` that does not touch has its history reset (the others' are the
/// caller's: the simulation resets them when it leaves them out of a wall's list). With a LaneContactLaw the
/// law runs on lane_width contacts at a time and the results are added in the same order as one at a time.
template <ContactLaw Law, KernelParticles P, class Particles, KernelLoads L, class Touch>
void wall_forces(const P& p, material::material_id wall_material, const vec3& reference,
                 const material::material_table& materials, const Law& law, real dt, real* history,
                 const Particles& particles, const L& out, geometry::wall_load& load, kernel_stats& stats,
                 Touch&& touch) {
  constexpr std::size_t hs = Law::history_size;
  if constexpr (LaneContactLaw<Law>) {
    using batch_t = wall_batch<hs>;
    batch_t batch;
    const auto run_batch = [&]() {
      batch.evaluate(law, dt);
      for (std::size_t m = 0; m < batch.size; ++m) {
        const index_t i = batch.particle[m];
        contact_geometry g;
        g.normal = vec3(batch.in[batch_t::nx][m], batch.in[batch_t::ny][m], batch.in[batch_t::nz][m]);
        g.overlap = batch.in[batch_t::overlap][m];
        g.lever_i = batch.in[batch_t::lever_i][m];
        for (std::size_t c = 0; c < hs; ++c)
          history[std::size_t(i) * hs + c] = batch.in[batch_t::history + c][m];
        add_wall_contact(
            p[i], i, g, vec3(batch.out[batch_t::fx][m], batch.out[batch_t::fy][m], batch.out[batch_t::fz][m]),
            vec3(batch.out[batch_t::tx][m], batch.out[batch_t::ty][m], batch.out[batch_t::tz][m]),
            batch.out[batch_t::rolling][m], reference, out[i], load, stats);
      }
      batch.size = 0;
    };
    std::size_t ahead = 0;
    for (const std::size_t i : particles) {
      if constexpr (requires { particles.data(); }) {
        // A wall's list skips most slots: fetch the particle, its history and its load a few
        // entries ahead, which the hardware prefetcher does not guess.
        if (++ahead + 8 <= particles.size()) {
          const std::size_t a = particles[ahead + 7];
          if constexpr (std::is_pointer_v<P>)
            __builtin_prefetch(p + a);
          else if constexpr (requires { p.prefetch(a); })
            p.prefetch(a);
          __builtin_prefetch(history + a * hs, 1);
          __builtin_prefetch(&out[a], 1);
        }
      }
      vec3 normal, wall_velocity;
      real overlap;
      if (!touch(i, normal, overlap, wall_velocity)) {
        for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
        continue;
      }
      vec3 v_rel;
      const contact_geometry g = wall_geometry(p[i], normal, overlap, wall_velocity, v_rel);
      batch.add(g, v_rel, materials.constants(p[i].material, wall_material), history + i * hs,
                static_cast<index_t>(i));
      if (batch.full()) run_batch();
    }
    run_batch();
  } else {
    for (const std::size_t i : particles) {
      vec3 normal, wall_velocity;
      real overlap;
      if (!touch(i, normal, overlap, wall_velocity)) {
        for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
        continue;
      }
      vec3 v_rel;
      const contact_geometry g = wall_geometry(p[i], normal, overlap, wall_velocity, v_rel);
      const contact_result r =
          law.evaluate(materials.constants(p[i].material, wall_material), g, v_rel, dt, history + i * hs);
      add_wall_contact(p[i], i, g, r.force, r.torque_i, r.rolling_i, reference, out[i], load, stats);
    }
  }
}

/// Contacts of the particles `particles` (store slots, ascending: a wall's list, or all slots
/// [begin, end) as slot_range{begin, end}) with a plane; `history` holds Law::history_size
/// reals per particle for this wall.
template <ContactLaw Law, KernelParticles P, class Particles, KernelLoads L>
void plane_forces(const P& p, const geometry::plane_wall& w, const material::material_table& materials,
                  const Law& law, real dt, real* history, const Particles& particles, const L& out,
                  geometry::wall_load& load, kernel_stats& stats) {
  wall_forces(p, w.material, w.point, materials, law, dt, history, particles, out, load, stats,
              [&](std::size_t i, vec3& normal, real& overlap, vec3& wall_velocity) {
                overlap = p[i].radius - w.distance(p[i].position);
                normal = w.normal;
                wall_velocity = w.velocity;
                return !(overlap <= 0);
              });
}

/// Contacts of the particles `particles` (as plane_forces()) with a vertical cylinder, on the
/// side the wall says.
template <ContactLaw Law, KernelParticles P, class Particles, KernelLoads L>
void cylinder_forces(const P& p, const geometry::cylinder_wall& w, const material::material_table& materials,
                     const Law& law, real dt, real* history, const Particles& particles, const L& out,
                     geometry::wall_load& load, kernel_stats& stats) {
  // +1 inside (overlap rho + r - R, normal towards the axis), -1 outside (R + r - rho, away).
  const real side = w.side == geometry::cylinder_side::inside ? 1 : -1;
  wall_forces(p, w.material, vec3(w.centre_x, w.centre_y, 0), materials, law, dt, history, particles, out,
              load, stats, [&](std::size_t i, vec3& normal, real& overlap, vec3& wall_velocity) {
                const real rx = p[i].position.x() - w.centre_x, ry = p[i].position.y() - w.centre_y;
                const real rho = std::sqrt(rx * rx + ry * ry);
                overlap = side * (rho - w.radius) + p[i].radius;
                const real z = p[i].position.z();
                if (overlap <= 0 || z < w.z_min || z > w.z_max || rho == 0) return false;
                normal = vec3(-side * rx / rho, -side * ry / rho, 0);
                // The wall's surface moves along e_r = (rx, ry) / rho at d(radius)/dt.
                wall_velocity = vec3(w.radial_velocity * rx / rho, w.radial_velocity * ry / rho, 0);
                return true;
              });
}

}  // namespace granulartriax::contact
