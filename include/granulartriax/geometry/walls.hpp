// SPDX-License-Identifier: MIT
// Rigid walls: infinite planes with prescribed velocity (the platens) and the inside of a finite
// vertical cylinder (the mould), with the force and torque accumulated on each wall every step.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace granulartriax::geometry {

/// An infinite plane through `point` whose unit `normal` points into the region the particles
/// occupy; it translates with `velocity`.
struct plane_wall {
  std::string name;              ///< label used in records and messages
  vec3 point = vec3::Zero();     ///< a point of the plane [m]
  vec3 normal = vec3::UnitZ();   ///< unit normal, towards the particles [-]
  vec3 velocity = vec3::Zero();  ///< prescribed translation velocity [m/s]
  material::material_id material = 0;

  /// Signed distance of x from the plane, positive on the particles' side [m].
  [[nodiscard]] real distance(const vec3& x) const { return (x - point).dot(normal); }
};

/// Which side of a cylinder_wall the particles are on.
enum class cylinder_side {
  inside,   ///< a mould: particles inside, pushed towards the axis
  outside,  ///< a rigid core: particles outside, pushed away from the axis
};

/// A cylinder with a vertical axis through (`centre_x`, `centre_y`), between `z_min` and
/// `z_max`: by default its inside (a mould, particles pushed towards the axis when they reach
/// it), with side = outside a rigid core (particles pushed away from the axis).
struct cylinder_wall {
  std::string name;
  real centre_x = 0, centre_y = 0;   ///< axis position [m]
  real radius = 0;                   ///< inner radius [m]
  real z_min = -1e30, z_max = 1e30;  ///< axial extent [m]
  real radial_velocity = 0;          ///< d(radius)/dt [m/s] (a servo-controlled wall moves it)
  material::material_id material = 0;
  cylinder_side side = cylinder_side::inside;
};

/// Force and torque that the particles exert on one wall in the last step.
struct wall_load {
  vec3 force = vec3::Zero();   ///< [N]
  vec3 torque = vec3::Zero();  ///< about the wall's reference point (plane point / axis at z=0) [N m]
  real normal_force = 0;       ///< sum of the normal contact force magnitudes (a cylinder's radial load) [N]
  std::size_t contacts = 0;
};

/// Checks a plane; throws config_error naming the wall.
inline void validate(const plane_wall& w) {
  const real n = w.normal.norm();
  if (!(std::abs(n - 1) < 1e-9))
    throw config_error("granulartriax::plane_wall '" + w.name +
                       "': normal must be a unit vector, its norm is " + std::to_string(n));
  if (!w.point.allFinite() || !w.velocity.allFinite())
    throw config_error("granulartriax::plane_wall '" + w.name + "': point and velocity must be finite");
}

/// Checks a cylinder; throws config_error naming the wall.
inline void validate(const cylinder_wall& w) {
  if (!(w.radius > 0) || !std::isfinite(w.radius))
    throw config_error("granulartriax::cylinder_wall '" + w.name + "': radius must be positive, got " +
                       std::to_string(w.radius) + " m");
  if (!(w.z_max > w.z_min))
    throw config_error("granulartriax::cylinder_wall '" + w.name + "': z_max must exceed z_min");
}

}  // namespace granulartriax::geometry
