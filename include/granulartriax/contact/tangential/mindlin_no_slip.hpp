// SPDX-License-Identifier: MIT
// Mindlin no-slip tangential force with history, bounded by a slip rule (paper eq. 2 and 4).
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/normal_force_measure.hpp>
#include <granulartriax/contact/tangential/slip_rules.hpp>
#include <granulartriax/core/spring_turn.hpp>
#include <granulartriax/material/material_table.hpp>

#include <cmath>
#include <cstddef>

namespace granulartriax::contact {

/// Mindlin no-slip tangential stiffness S_t = 8 G* sqrt(R* delta) [N/m] (paper eq. 2).
/// \param effective_shear G* [Pa] \param contact_radius sqrt(R* delta) [m]
template <class Scalar>
constexpr Scalar mindlin_stiffness(Scalar effective_shear, Scalar contact_radius) {
  return Scalar(8) * effective_shear * contact_radius;
}

/// Turns the stored tangential spring `spring` [m] into the tangent plane of the current normal
/// `n`, keeping its length (the contact frame rotates with the pair; LIGGGHTS and LAMMPS do the
/// same), then adds the tangential displacement of this step, v_t dt.
/// The projection s - (s.n) n shortens the spring by the factor sqrt(1 - x), x = (s.n)^2 / |s|^2,
/// so the length is restored by 1 / sqrt(1 - x). The normal turns by a tiny angle per step
/// (x ~ 1e-12 or less), and there 1 + x/2 + 3x^2/8 equals that factor to 5x^3/16 < 4e-19
/// (below double rounding), without a square root; larger turns take the exact form. A spring
/// along n is dropped (spring_turn_floor).
inline void rotate_and_advance_spring(vec3& spring, const vec3& n, const vec3& v_t, real dt) {
  const real length2 = spring.squaredNorm();
  if (length2 > 0) {
    const real along = spring.dot(n);
    vec3 projected = spring - along * n;
    const real x = along * along / length2;
    if (x < real(1e-6)) {
      projected *= 1 + x * (real(0.5) + real(0.375) * x);
    } else {
      const real p2 = projected.squaredNorm();
      if (p2 > spring_turn_floor * length2)
        projected *= std::sqrt(length2 / p2);
      else
        projected = vec3::Zero();  // along n: nothing in the plane to keep
    }
    spring = projected;
  }
  spring += v_t * dt;
}

/// rotate_and_advance_spring() on lane_width springs: both branches in every lane, each lane
/// keeping the one its scalar form takes. The exact form's square root and division are skipped
/// when no lane needs them (almost always: the normal turns by ~1e-6 rad per step).
[[gnu::always_inline]] inline void rotate_and_advance_spring(lane3& spring, const lane3& n, const lane3& v_t,
                                                             real dt) {
  const lane length2 = dot(spring, spring);
  const lane along = dot(spring, n);
  const lane3 projected = spring - along * n;
  const lane x = along * along / length2;  // NaN where length2 = 0; those lanes keep `spring`
  const lane_mask small = x < real(1e-6);
  const lane_mask stored = length2 > 0;
  lane factor = 1 + x * (real(0.5) + real(0.375) * x);
  if (!std::experimental::all_of(small || !stored)) {
    const lane p2 = dot(projected, projected);
    const lane exact = sqrt(length2 / p2);
    std::experimental::where(!small, factor) = select(p2 > lane(spring_turn_floor) * length2, exact, lane(0));
  }
  assign_where(stored, spring, projected * factor);
  spring = spring + v_t * lane(dt);
}

/// Tangential model: Mindlin no-slip with a history spring of 3 components (paper eq. 2, 4):
/// F_t = -S_t xi - eta_t v_t with S_t = 8 G* sqrt(R* delta), bounded by the Coulomb limit
/// F_crit = mu_s F_n as the slip rule says (tangential/slip_rules.hpp).
/// \tparam Rule a SlipRule (elastic_cap, the default; elastic_cap_damped_sticking;
///   total_cap_elastic_share)
/// \tparam CapNormal the NormalForceMeasure F_n of the Coulomb limit (elastic_normal_force, the
///   default, as eq. 1-5 define F_n; total_normal_force)
template <SlipRule Rule = elastic_cap, NormalForceMeasure CapNormal = elastic_normal_force>
struct mindlin {
  static constexpr std::size_t history_size = 3;

  /// Tangential force on i [N]. `v_t` is the tangential relative velocity of i against j at the
  /// contact point [m/s]; `history` holds the spring xi [m] (x, y, z), updated in place.
  template <class Damping>
  vec3 evaluate(const material::pair_constants& c, const contact_geometry& g, const normal_state& ns,
                const vec3& v_t, real dt, const Damping& damping, real* history) const {
    vec3 spring(history[0], history[1], history[2]);
    rotate_and_advance_spring(spring, g.normal, v_t, dt);
    const real stiffness = mindlin_stiffness(c.effective_shear, ns.contact_radius);
    const real eta = damping.coefficient(c, stiffness, g.mass);
    const real critical = c.static_friction * CapNormal::of(ns);
    const vec3 f = Rule::force(spring, v_t, stiffness, eta, critical);
    history[0] = spring.x();
    history[1] = spring.y();
    history[2] = spring.z();
    return f;
  }

  /// evaluate() on lane_width contacts; `history` holds 3 lanes (x, y, z of the springs).
  template <class Damping>
  [[gnu::always_inline]] lane3 evaluate_lanes(const constants_lanes& c, const geometry_lanes& g,
                                              const normal_lanes& ns, const lane3& v_t, real dt,
                                              const Damping& damping, lane* history) const {
    lane3 spring{history[0], history[1], history[2]};
    rotate_and_advance_spring(spring, g.normal, v_t, dt);
    const lane stiffness = mindlin_stiffness(c.effective_shear, ns.contact_radius);
    const lane eta = damping.coefficient_lanes(c, stiffness, g.mass);
    const lane critical = c.static_friction * CapNormal::of(ns);
    const lane3 f = Rule::force(spring, v_t, stiffness, eta, critical);
    history[0] = spring.x;
    history[1] = spring.y;
    history[2] = spring.z;
    return f;
  }
};

/// EDEM's "Hertz-Mindlin (no slip)" tangential part as the paper states it: the default.
using mindlin_no_slip = mindlin<>;
/// LIGGGHTS 3.8 `tangential history`: the cap mu_s |F_n + F_n^d|, damping only while sticking.
using mindlin_liggghts_history = mindlin<elastic_cap_damped_sticking, total_normal_force>;

/// Tangential model: none (frictionless contacts).
struct no_tangential {
  static constexpr std::size_t history_size = 0;
  template <class Damping>
  vec3 evaluate(const material::pair_constants&, const contact_geometry&, const normal_state&, const vec3&,
                real, const Damping&, real*) const {
    return vec3::Zero();
  }
  template <class Damping>
  lane3 evaluate_lanes(const constants_lanes&, const geometry_lanes&, const normal_lanes&, const lane3&, real,
                       const Damping&, lane*) const {
    return {lane(0), lane(0), lane(0)};
  }
};

}  // namespace granulartriax::contact
