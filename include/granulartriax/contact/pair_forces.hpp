// SPDX-License-Identifier: MIT
// Kernel drivers: particle-particle contacts over a half Verlet list, and particle-wall contacts.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace granulartriax::contact {

/// What the contact kernels read of one particle, packed into 96 bytes: a neighbour costs one
/// cache line for the distance test (the first 32 bytes never straddle two) and one more when it
/// touches, where the store's one array per field would cost a line (and a pointer register) per
/// field. pack() fills it every step.
struct alignas(32) kernel_particle {
  vec3 position;                    ///< [m]
  real radius;                      ///< [m]
  vec3 velocity;                    ///< [m/s]
  real inv_mass;                    ///< 1/m [1/kg]
  vec3 angular_velocity;            ///< [rad/s]
  material::material_id material;
};
static_assert(sizeof(kernel_particle) == 96);

/// What the contact kernels add to one particle, one cache line: force [N], torque [N m], and the
/// magnitude of the rolling-friction torque [N m] that acts along -omega_hat (eq. 5).
struct alignas(64) kernel_load {
  vec3 force = vec3::Zero();
  vec3 torque = vec3::Zero();
  real rolling = 0;
};
static_assert(sizeof(kernel_load) == 64);

/// Copies particles [begin, end) of the store into `out` (indexed like the store).
inline void pack(const storage::particle_store& s, std::size_t begin, std::size_t end,
                 kernel_particle* out) {
  for (std::size_t i = begin; i < end; ++i) {
    kernel_particle& p = out[i];
    p.position = s.position(i);
    p.radius = s.radius[i];
    p.velocity = s.velocity(i);
    p.inv_mass = s.inv_mass[i];
    p.angular_velocity = s.angular_velocity(i);
    p.material = s.material[i];
  }
}

/// What a kernel saw, for diagnostics and fault detection.
struct kernel_stats {
  std::size_t contacts = 0;        ///< touching pairs (or particle-wall contacts)
  real worst_overlap_ratio = 0;    ///< max over contacts of delta / min(r_i, r_j) [-]
  index_t worst_i = 0, worst_j = 0;

  /// Records a contact of overlap `overlap` [m] between i and j (j = -1 for a wall) whose smaller
  /// radius is `min_radius` [m]. The ratio is divided out only when it is a new worst.
  void record(real overlap, real min_radius, index_t i, index_t j) {
    ++contacts;
    if (overlap > worst_overlap_ratio * min_radius) {
      worst_overlap_ratio = overlap / min_radius;
      worst_i = i;
      worst_j = j;
    }
  }

  void merge(const kernel_stats& o) {
    contacts += o.contacts;
    if (o.worst_overlap_ratio > worst_overlap_ratio) {
      worst_overlap_ratio = o.worst_overlap_ratio;
      worst_i = o.worst_i;
      worst_j = o.worst_j;
    }
  }
};

/// Contacts of rows [row_begin, row_end) of the half list. History of entries that do not touch
/// is reset, so a contact that opens and closes again starts with a fresh spring. Particle i's
/// sums are kept in registers over its row and added to `out[i]` once; each j receives its share
/// per contact.
template <ContactLaw Law>
void pair_forces(const kernel_particle* p, neighbour::verlet_list& list,
                 const material::material_table& materials, const Law& law, real dt,
                 std::size_t row_begin, std::size_t row_end, kernel_load* out,
                 kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  real* hist = list.history.data();
  kernel_stats st = stats;  // a local copy stays in registers

  for (std::size_t i = row_begin; i < row_end; ++i) {
    const kernel_particle& a = p[i];
    const material::pair_constants* row = table + a.material * nmat;
    vec3 force_i = vec3::Zero(), torque_i = vec3::Zero();
    real rolling_i = 0;
    for (index_t k = off[i]; k < off[i + 1]; ++k) {
      const index_t j = nb[k];
      const kernel_particle& b = p[j];
      const vec3 dx = a.position - b.position;
      const real d2 = dx.squaredNorm();
      const real sum = a.radius + b.radius;
      if (d2 >= sum * sum) {
        for (std::size_t c = 0; c < hs; ++c) hist[k * hs + c] = 0;
        continue;
      }
      const real d = std::sqrt(d2);
      // One division for three reciprocals: 1/d, 1/(r_i + r_j) and 1/(1/m_i + 1/m_j).
      const real inv_mass_sum = a.inv_mass + b.inv_mass;
      const real inv = 1 / (d * sum * inv_mass_sum);
      contact_geometry g;
      g.normal = dx * (sum * inv_mass_sum * inv);
      g.overlap = sum - d;
      g.radius = a.radius * b.radius * (d * inv_mass_sum * inv);  // R* = r_i r_j / (r_i + r_j)
      g.mass = d * sum * inv;                                     // m* = 1 / (1/m_i + 1/m_j)
      g.lever_i = a.radius - 0.5 * g.overlap;
      g.lever_j = b.radius - 0.5 * g.overlap;
      const vec3 v_rel = a.velocity - b.velocity -
                         (g.lever_i * a.angular_velocity + g.lever_j * b.angular_velocity).cross(g.normal);
      const contact_result r = law.evaluate(row[b.material], g, v_rel, dt, hist + k * hs);
      force_i += r.force;
      torque_i += r.torque_i;
      rolling_i += r.rolling_i;
      kernel_load& lj = out[j];
      lj.force -= r.force;
      lj.torque += r.torque_j;
      lj.rolling += r.rolling_j;
      st.record(g.overlap, std::min(a.radius, b.radius), static_cast<index_t>(i), j);
    }
    kernel_load& li = out[i];
    li.force += force_i;
    li.torque += torque_i;
    li.rolling += rolling_i;
  }
  stats = st;
}

/// Evaluates the contact of particle i with a wall given the wall's normal at the contact (from
/// the wall to the particle), the overlap and the wall's velocity at the contact point; adds the
/// particle's force to `out` and the reaction to `load` (torque about `reference`, and the
/// magnitude of the normal force to load.normal_force, the radial load of a cylinder).
template <ContactLaw Law>
void wall_contact(const kernel_particle& p, std::size_t i, const vec3& normal, real overlap,
                  const vec3& wall_velocity, const vec3& reference,
                  const material::pair_constants& c, const Law& law, real dt, real* history,
                  kernel_load& out, geometry::wall_load& load, kernel_stats& stats) {
  contact_geometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.radius = p.radius;
  g.mass = 1 / p.inv_mass;
  g.lever_i = p.radius - 0.5 * overlap;
  g.lever_j = 0;
  const vec3 v_rel = p.velocity - g.lever_i * p.angular_velocity.cross(normal) - wall_velocity;
  const contact_result r = law.evaluate(c, g, v_rel, dt, history);
  out.force += r.force;
  out.torque += r.torque_i;
  out.rolling += r.rolling_i;
  const vec3 point = p.position - g.lever_i * normal;
  load.force -= r.force;
  load.torque -= (point - reference).cross(r.force);
  load.normal_force += std::abs(r.force.dot(normal));
  ++load.contacts;
  stats.record(overlap, p.radius, static_cast<index_t>(i), static_cast<index_t>(-1));
}

/// Contacts of particles [begin, end) with a plane; `history` holds Law::history_size reals per
/// particle for this wall.
template <ContactLaw Law>
void plane_forces(const kernel_particle* p, const geometry::plane_wall& w,
                  const material::material_table& materials, const Law& law, real dt,
                  real* history, std::size_t begin, std::size_t end, kernel_load* out,
                  geometry::wall_load& load, kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  for (std::size_t i = begin; i < end; ++i) {
    const real overlap = p[i].radius - w.distance(p[i].position);
    if (overlap <= 0) {
      for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
      continue;
    }
    wall_contact(p[i], i, w.normal, overlap, w.velocity, w.point,
                 materials.constants(p[i].material, w.material), law, dt, history + i * hs,
                 out[i], load, stats);
  }
}

/// Contacts of particles [begin, end) with a vertical cylinder, on the side the wall says.
template <ContactLaw Law>
void cylinder_forces(const kernel_particle* p, const geometry::cylinder_wall& w,
                     const material::material_table& materials, const Law& law, real dt,
                     real* history, std::size_t begin, std::size_t end, kernel_load* out,
                     geometry::wall_load& load, kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  const vec3 axis_point(w.centre_x, w.centre_y, 0);
  // +1 inside (overlap rho + r - R, normal towards the axis), -1 outside (R + r - rho, away).
  const real side = w.side == geometry::cylinder_side::inside ? 1 : -1;
  for (std::size_t i = begin; i < end; ++i) {
    const real rx = p[i].position.x() - w.centre_x, ry = p[i].position.y() - w.centre_y;
    const real rho = std::sqrt(rx * rx + ry * ry);
    const real overlap = side * (rho - w.radius) + p[i].radius;
    const real z = p[i].position.z();
    if (overlap <= 0 || z < w.z_min || z > w.z_max || rho == 0) {
      for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
      continue;
    }
    const vec3 normal(-side * rx / rho, -side * ry / rho, 0);
    // The wall's surface moves along e_r = (rx, ry) / rho at d(radius)/dt.
    wall_contact(p[i], i, normal, overlap, vec3(w.radial_velocity * rx / rho, w.radial_velocity * ry / rho, 0), axis_point,
                 materials.constants(p[i].material, w.material), law, dt, history + i * hs,
                 out[i], load, stats);
  }
}

} // namespace granulartriax::contact
