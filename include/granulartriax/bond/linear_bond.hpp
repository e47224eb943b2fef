// SPDX-License-Identifier: MIT
// The linear bond law: normal spring k_n, incremental tangential spring k_t, optional damping.
#pragma once

#include <granulartriax/bond/concepts.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/spring_turn.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <string>

namespace granulartriax::bond {

/// Turns the tangential spring `spring` [m] into the plane normal to `n`, keeping its length
/// (the bond frame turns with the pair), then adds this step's tangential displacement v_t dt.
/// The same update as the contact law's tangential spring (contact/tangential/mindlin_no_slip).
/// A spring along n has nothing in the plane to keep and is dropped (spring_turn_floor).
inline void rotate_and_advance(vec3& spring, const vec3& n, const vec3& v_t, real dt) {
  const real length2 = spring.squaredNorm();
  if (length2 > 0) {
    vec3 projected = spring - spring.dot(n) * n;
    const real p2 = projected.squaredNorm();
    if (p2 > spring_turn_floor * length2)
      projected *= std::sqrt(length2 / p2);
    else
      projected = vec3::Zero();
    spring = projected;
  }
  spring += v_t * dt;
}

/// rotate_and_advance() on lane_width springs: both sides of its branches computed, and each
/// lane keeping the one the scalar form takes.
[[gnu::always_inline]] inline void rotate_and_advance_lanes(lane3& spring, const lane3& n, const lane3& v_t,
                                                            real dt) {
  const lane zero(0);
  const lane length2 = dot(spring, spring);
  lane3 projected = spring - dot(spring, n) * n;
  const lane p2 = dot(projected, projected);
  const lane_mask kept = p2 > lane(spring_turn_floor) * length2;
  assign_where(kept, projected, projected * std::experimental::sqrt(length2 / p2));
  assign_where(!kept, projected, lane3{zero, zero, zero});
  assign_where(length2 > zero, spring, projected);
  spring = spring + v_t * lane(dt);
}

/// Linear elastic bond between two spheres (the paper's membrane bonds, section 3.2):
///   normal:     F_n = -k_n (d - d_0) n - eta_n (v_rel . n) n        (tension pulls i towards j)
///   tangential: xi  += v_t dt (xi turned into the current tangent plane first),
///               F_t = -k_t xi - eta_t v_t,
/// with n the unit vector from j to i, d the centre distance, d_0 the rest length and v_rel the
/// velocity of i's contact point relative to j's (spins included). F_t acts at the contact
/// point, so it also exerts the torques -lever n x F_t on each particle. Bonds never break and
/// carry no bending or twisting moment. They act in addition to the contact law: two bonded
/// particles that are pressed together also feel their Hertz-Mindlin contact.
/// The defaults are the paper's calibrated values (300 N/m, 150 N/m) without damping.
struct linear_bond {
  real normal_stiffness = 300;      ///< k_n [N/m], > 0
  real tangential_stiffness = 150;  ///< k_t [N/m], >= 0 (0: central springs only)
  real normal_damping = 0;          ///< eta_n [N s/m], >= 0
  real tangential_damping = 0;      ///< eta_t [N s/m], >= 0

  /// Throws config_error naming the parameter when a stiffness or damping is out of range.
  void validate() const {
    const std::string who = "granulartriax::bond::linear_bond: ";
    if (!(normal_stiffness > 0) || !std::isfinite(normal_stiffness))
      throw config_error(who + "normal_stiffness must be positive, got " + std::to_string(normal_stiffness) +
                         " N/m");
    if (!(tangential_stiffness >= 0) || !std::isfinite(tangential_stiffness))
      throw config_error(who + "tangential_stiffness must be >= 0, got " +
                         std::to_string(tangential_stiffness) + " N/m");
    if (!(normal_damping >= 0) || !std::isfinite(normal_damping))
      throw config_error(who + "normal_damping must be >= 0, got " + std::to_string(normal_damping) +
                         " N s/m");
    if (!(tangential_damping >= 0) || !std::isfinite(tangential_damping))
      throw config_error(who + "tangential_damping must be >= 0, got " + std::to_string(tangential_damping) +
                         " N s/m");
  }

  /// f(name, value) for the four parameters, in the order above.
  template <class F>
  void for_each_parameter(F&& f) const {
    f("normal_stiffness", normal_stiffness);
    f("tangential_stiffness", tangential_stiffness);
    f("normal_damping", normal_damping);
    f("tangential_damping", tangential_damping);
  }

  /// Force on i and torques of one bond; advances the tangential spring `spring` [m].
  /// \param g geometry of the bond \param v_rel velocity of i's contact point relative to j's
  /// [m/s] \param dt time step [s]
  [[nodiscard]] bond_result evaluate(const bond_geometry& g, const vec3& v_rel, real dt, vec3& spring) const {
    const vec3& n = g.normal;
    const real v_n = v_rel.dot(n);
    const real f_n = -normal_stiffness * (g.length - g.rest_length) - normal_damping * v_n;
    const vec3 v_t = v_rel - v_n * n;
    rotate_and_advance(spring, n, v_t, dt);
    const vec3 f_t = -tangential_stiffness * spring - tangential_damping * v_t;
    bond_result r;
    r.force = f_n * n + f_t;
    const vec3 n_x_ft = n.cross(f_t);
    r.torque_i = -g.lever_i * n_x_ft;
    r.torque_j = -g.lever_j * n_x_ft;
    return r;
  }

  /// evaluate() on lane_width bonds, each lane with the same operations in the same order.
  [[nodiscard]] bond_result_lanes evaluate_lanes(const bond_geometry_lanes& g, const lane3& v_rel, real dt,
                                                 lane3& spring) const {
    const lane3& n = g.normal;
    const lane v_n = dot(v_rel, n);
    const lane f_n = lane(-normal_stiffness) * (g.length - g.rest_length) - lane(normal_damping) * v_n;
    const lane3 v_t = v_rel - v_n * n;
    rotate_and_advance_lanes(spring, n, v_t, dt);
    const lane3 f_t = lane(-tangential_stiffness) * spring - lane(tangential_damping) * v_t;
    bond_result_lanes r;
    r.force = f_n * n + f_t;
    const lane3 n_x_ft = cross(n, f_t);
    r.torque_i = -g.lever_i * n_x_ft;
    r.torque_j = -g.lever_j * n_x_ft;
    return r;
  }
};

static_assert(LaneBondLaw<linear_bond> && DescribedBondLaw<linear_bond>);

}  // namespace granulartriax::bond
