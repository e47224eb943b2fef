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

/// Where a kernel adds forces [N], torques [N m] and rolling-torque magnitudes [N m]: the store's
/// own arrays for the first thread, a private buffer for each further thread.
struct force_sink {
  real *fx, *fy, *fz, *tx, *ty, *tz, *roll;

  void add(std::size_t i, const vec3& f, const vec3& t, real r) const {
    fx[i] += f.x(); fy[i] += f.y(); fz[i] += f.z();
    tx[i] += t.x(); ty[i] += t.y(); tz[i] += t.z();
    roll[i] += r;
  }
};

/// What a kernel saw, for diagnostics and fault detection.
struct kernel_stats {
  std::size_t contacts = 0;        ///< touching pairs (or particle-wall contacts)
  real worst_overlap_ratio = 0;    ///< max over contacts of delta / min(r_i, r_j) [-]
  index_t worst_i = 0, worst_j = 0;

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
/// is reset, so a contact that opens and closes again starts with a fresh spring.
template <ContactLaw Law>
void pair_forces(const storage::particle_store& s, neighbour::verlet_list& list,
                 const material::material_table& materials, const Law& law, real dt,
                 std::size_t row_begin, std::size_t row_end, const force_sink& out,
                 kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  const real* px = s.position.x.data(); const real* py = s.position.y.data(); const real* pz = s.position.z.data();
  const real* vx = s.velocity.x.data(); const real* vy = s.velocity.y.data(); const real* vz = s.velocity.z.data();
  const real* wx = s.angular_velocity.x.data(); const real* wy = s.angular_velocity.y.data(); const real* wz = s.angular_velocity.z.data();
  const real* rad = s.radius.data();
  const real* im = s.inv_mass.data();
  const material::material_id* mat = s.material.data();
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  real* hist = list.history.data();

  for (std::size_t i = row_begin; i < row_end; ++i) {
    const vec3 xi(px[i], py[i], pz[i]);
    const vec3 vi(vx[i], vy[i], vz[i]);
    const vec3 wi(wx[i], wy[i], wz[i]);
    const real ri = rad[i];
    const material::pair_constants* row = table + mat[i] * nmat;
    for (index_t k = off[i]; k < off[i + 1]; ++k) {
      const index_t j = nb[k];
      const vec3 dx = xi - vec3(px[j], py[j], pz[j]);
      const real d2 = dx.squaredNorm();
      const real sum = ri + rad[j];
      if (d2 >= sum * sum) {
        for (std::size_t c = 0; c < hs; ++c) hist[k * hs + c] = 0;
        continue;
      }
      const real d = std::sqrt(d2);
      contact_geometry g;
      g.normal = dx / d;
      g.overlap = sum - d;
      g.radius = ri * rad[j] / sum;
      g.mass = 1 / (im[i] + im[j]);
      g.lever_i = ri - 0.5 * g.overlap;
      g.lever_j = rad[j] - 0.5 * g.overlap;
      const vec3 wj(wx[j], wy[j], wz[j]);
      const vec3 v_rel = vi - vec3(vx[j], vy[j], vz[j]) - (g.lever_i * wi + g.lever_j * wj).cross(g.normal);
      const contact_result r = law.evaluate(row[mat[j]], g, v_rel, dt, hist + k * hs);
      out.add(i, r.force, r.torque_i, r.rolling_i);
      out.add(j, -r.force, r.torque_j, r.rolling_j);
      ++stats.contacts;
      const real ratio = g.overlap / std::min(ri, rad[j]);
      if (ratio > stats.worst_overlap_ratio) {
        stats.worst_overlap_ratio = ratio;
        stats.worst_i = static_cast<index_t>(i);
        stats.worst_j = j;
      }
    }
  }
}

/// Evaluates the contact of particle i with a wall given the wall's normal at the contact (from
/// the wall to the particle), the overlap and the wall's velocity at the contact point; adds the
/// particle's force to `out` and the reaction to `load` (torque about `reference`).
template <ContactLaw Law>
void wall_contact(const storage::particle_store& s, std::size_t i, const vec3& normal,
                  real overlap, const vec3& wall_velocity, const vec3& reference,
                  const material::pair_constants& c, const Law& law, real dt, real* history,
                  const force_sink& out, geometry::wall_load& load, kernel_stats& stats) {
  contact_geometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.radius = s.radius[i];
  g.mass = 1 / s.inv_mass[i];
  g.lever_i = s.radius[i] - 0.5 * overlap;
  g.lever_j = 0;
  const vec3 v_rel = s.velocity(i) - g.lever_i * s.angular_velocity(i).cross(normal) - wall_velocity;
  const contact_result r = law.evaluate(c, g, v_rel, dt, history);
  out.add(i, r.force, r.torque_i, r.rolling_i);
  const vec3 point = s.position(i) - g.lever_i * normal;
  load.force -= r.force;
  load.torque -= (point - reference).cross(r.force);
  ++load.contacts;
  ++stats.contacts;
  const real ratio = overlap / s.radius[i];
  if (ratio > stats.worst_overlap_ratio) {
    stats.worst_overlap_ratio = ratio;
    stats.worst_i = static_cast<index_t>(i);
    stats.worst_j = static_cast<index_t>(-1);
  }
}

/// Contacts of particles [begin, end) with a plane; `history` holds Law::history_size reals per
/// particle for this wall.
template <ContactLaw Law>
void plane_forces(const storage::particle_store& s, const geometry::plane_wall& w,
                  const material::material_table& materials, const Law& law, real dt,
                  real* history, std::size_t begin, std::size_t end, const force_sink& out,
                  geometry::wall_load& load, kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  for (std::size_t i = begin; i < end; ++i) {
    const real overlap = s.radius[i] - w.distance(s.position(i));
    if (overlap <= 0) {
      for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
      continue;
    }
    wall_contact(s, i, w.normal, overlap, w.velocity, w.point,
                 materials.constants(s.material[i], w.material), law, dt, history + i * hs, out,
                 load, stats);
  }
}

/// Contacts of particles [begin, end) with the inside of a vertical cylinder.
template <ContactLaw Law>
void cylinder_forces(const storage::particle_store& s, const geometry::cylinder_wall& w,
                     const material::material_table& materials, const Law& law, real dt,
                     real* history, std::size_t begin, std::size_t end, const force_sink& out,
                     geometry::wall_load& load, kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  const vec3 axis_point(w.centre_x, w.centre_y, 0);
  for (std::size_t i = begin; i < end; ++i) {
    const real rx = s.position.x[i] - w.centre_x, ry = s.position.y[i] - w.centre_y;
    const real rho = std::sqrt(rx * rx + ry * ry);
    const real overlap = rho + s.radius[i] - w.radius;
    const real z = s.position.z[i];
    if (overlap <= 0 || z < w.z_min || z > w.z_max || rho == 0) {
      for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
      continue;
    }
    const vec3 normal(-rx / rho, -ry / rho, 0);
    wall_contact(s, i, normal, overlap, -w.radial_velocity * normal, axis_point,
                 materials.constants(s.material[i], w.material), law, dt, history + i * hs, out,
                 load, stats);
  }
}

} // namespace granulartriax::contact
