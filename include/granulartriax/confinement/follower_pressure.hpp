// SPDX-License-Identifier: MIT
// A true follower pressure on the membrane's own surface: each triangle of the lattice carries
// P A n, shared among its three vertices (beyond the paper, which states the limits of eq. 8).
#pragma once

#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/confinement/imposed_force.hpp>
#include <granulartriax/confinement/ramp.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace granulartriax::confinement {

/// Parameters of follower_pressure.
struct follower_pressure_params {
  real pressure = 100e3;   ///< P [Pa], > 0
  linear_ramp ramp{0, 1};  ///< P grows linearly from 0
  /// Multiplies the load of every triangle [-], in (0, 1]. The triangles join the particles'
  /// centres, at R_c from the axis; for the contact pressure on the specimen's surface (the
  /// membrane's inner side, R_c - r_m) to be P, pass (R_c - r_m) / R_c, as the triaxial test does.
  real area_scale = 1;
};

/// Force on each vertex of a triangle (a, b, c) under pressure p [Pa] acting against the
/// triangle's area vector A n = (b - a) x (c - a) / 2: -p A n / 3 [N].
inline vec3 triangle_vertex_force(const vec3& a, const vec3& b, const vec3& c, real p) {
  return (-p / 6) * (b - a).cross(c - a);
}

/// The pressure acts on the membrane surface itself, triangle by triangle, from the triangles'
/// current area vectors, so it stays right under large and non-axisymmetric bulging and with
/// rotating platens — the two limitations the paper states for eq. 8. The triangles are given
/// by particle index with a vertex order whose area vector (b - a) x (c - a) points outwards,
/// away from the specimen (membrane::hexagonal_membrane provides them); a permute hook keeps
/// them right when the store is re-sorted. On a closed surface the forces of a uniform pressure
/// add up to zero exactly, whatever its shape.
class follower_pressure : public imposed_force {
public:
  /// Unset: the protocol sets it up with install(sim, frame).
  follower_pressure() = default;
  follower_pressure(follower_pressure_params p, std::vector<std::array<index_t, 3>> triangles) : m_p(p) {
    m_triangles = std::move(triangles);
    validate();
  }

  static constexpr int parameter_code = 1;

  /// P on the frame's triangles, scaled by (R_c - r_m) / R_c so that the contact pressure on the
  /// specimen's surface is P; then install(sim).
  template <class Sim>
  void install(Sim& sim, const confinement_frame& f) {
    m_p = {.pressure = f.pressure, .ramp = f.ramp, .area_scale = f.loaded_radius() / f.membrane_radius};
    m_triangles = f.triangles ? *f.triangles : std::vector<std::array<index_t, 3>>{};
    m_axis_x = f.axis_x;
    m_axis_y = f.axis_y;
    validate();
    install(sim);
  }

  /// Registers the force hook and the permute hook that keeps the triangles right through
  /// re-sorts. Both read this object: it must stay where it is while the simulation runs.
  template <class Sim>
  void install(Sim& sim) {
    const std::size_t n = sim.particles().size();
    for (const auto& t : m_triangles)
      for (index_t v : t)
        if (v >= n)
          throw config_error("granulartriax::follower_pressure: triangle vertex " + std::to_string(v) +
                             " is not a particle (" + std::to_string(n) + " particles)");
    sim.add_force_hook(
        [this](Sim& x) {
          apply(x.particles(), m_p.ramp(x.time()) * m_p.pressure * m_p.area_scale, m_triangles);
        },
        "confinement");
    sim.add_permute_hook([this](const std::vector<index_t>& new_to_old) {
      m_old_to_new.resize(new_to_old.size());
      for (std::size_t k = 0; k < new_to_old.size(); ++k)
        m_old_to_new[new_to_old[k]] = static_cast<index_t>(k);
      for (auto& t : m_triangles)
        for (index_t& v : t) v = m_old_to_new[v];
    });
  }

  [[nodiscard]] real target_pressure() const { return m_p.pressure; }
  template <class Sim>
  [[nodiscard]] real applied_pressure(const Sim& sim) const {
    return m_p.ramp(sim.time()) * m_p.pressure;
  }

  /// radial_inward_force() about the frame's axis (the origin before install(sim, frame)).
  template <class Sim>
  [[nodiscard]] real radial_inward_force(const Sim& sim) const {
    return radial_inward_force(sim, m_axis_x, m_axis_y);
  }
  /// The sum of the inward radial components (about the vertical axis through (axis_x, axis_y)
  /// [m]) of the forces it applies now to the free (not group_fixed) vertices [N]: the
  /// confinement term of the membrane's force balance.
  template <class Sim>
  [[nodiscard]] real radial_inward_force(const Sim& sim, real axis_x, real axis_y) const {
    const auto& s = sim.particles();
    const real p = m_p.ramp(sim.time()) * m_p.pressure * m_p.area_scale;
    real sum = 0;
    for (const auto& t : m_triangles) {
      const vec3 f = triangle_vertex_force(s.position(t[0]), s.position(t[1]), s.position(t[2]), p);
      for (index_t v : t) {
        if (s.groups[v] & storage::group_fixed) continue;
        const real dx = s.position.x[v] - axis_x, dy = s.position.y[v] - axis_y, rho = std::hypot(dx, dy);
        if (rho > 0) sum -= (f.x() * dx + f.y() * dy) / rho;
      }
    }
    return sum;
  }
  /// The triangles it loads, as slots of the store now.
  [[nodiscard]] const std::vector<std::array<index_t, 3>>& triangles() const { return m_triangles; }

  /// Adds -p A n / 3 to the three vertices of every triangle.
  static void apply(storage::particle_store& s, real p,
                    const std::vector<std::array<index_t, 3>>& triangles) {
    if (p == 0) return;
    for (const auto& t : triangles) {
      const vec3 f = triangle_vertex_force(s.position(t[0]), s.position(t[1]), s.position(t[2]), p);
      for (index_t v : t) s.force.add(v, f);
    }
  }

private:
  void validate() const {
    const std::string who = "granulartriax::follower_pressure";
    if (!(m_p.pressure > 0) || !std::isfinite(m_p.pressure))
      throw config_error(who + ": pressure must be positive, got " + std::to_string(m_p.pressure) + " Pa");
    if (m_triangles.empty()) throw config_error(who + ": no triangles to load");
    if (!(m_p.area_scale > 0 && m_p.area_scale <= 1))
      throw config_error(who + ": area_scale must lie in (0, 1], got " + std::to_string(m_p.area_scale));
    m_p.ramp.validate(who);
  }

  follower_pressure_params m_p;
  std::vector<std::array<index_t, 3>> m_triangles;
  std::vector<index_t> m_old_to_new;  ///< scratch of the permute hook
  real m_axis_x = 0, m_axis_y = 0;    ///< the specimen axis of radial_inward_force(sim) [m]
};

static_assert(ConfinementPolicy<follower_pressure>);

}  // namespace granulartriax::confinement
