// SPDX-License-Identifier: MIT
// Rolling friction as a constant directional torque (paper eq. 5, EDEM's "type A" model).
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/normal_force_measure.hpp>
#include <granulartriax/material/material_table.hpp>

#include <concepts>
#include <cstddef>

namespace granulartriax::contact {

/// The lever of the rolling torque on each body: the distance from its centre to the contact
/// point, R_i of eq. 5 (r_i - delta/2 for a pair; EDEM, the paper).
struct contact_point_lever {
  template <class Geometry>
  [[nodiscard, gnu::always_inline]] static auto on_i(const Geometry& g) {
    return g.lever_i;
  }
  template <class Geometry>
  [[nodiscard, gnu::always_inline]] static auto on_j(const Geometry& g) {
    return g.lever_j;
  }
};

/// The lever of LIGGGHTS 3.8 `rolling_friction cdt` between two particles: the reduced radius R*
/// on both bodies. On a wall contact R* = r_i here, where LIGGGHTS takes the distance to the
/// contact point (0.3 % apart for glass at 3.9 m/s).
struct reduced_radius_lever {
  template <class Geometry>
  [[nodiscard, gnu::always_inline]] static auto on_i(const Geometry& g) {
    return g.radius;
  }
  template <class Geometry>
  [[nodiscard, gnu::always_inline]] static auto on_j(const Geometry& g) {
    return g.radius;
  }
};

/// RollingLever: `T::on_i(g)` and `T::on_j(g)`, the levers [m] of the rolling torque on the two
/// bodies, for contact_geometry (real) and geometry_lanes (lane).
/// Models: contact_point_lever, reduced_radius_lever.
template <class T>
concept RollingLever = requires(const contact_geometry& g, const geometry_lanes& l) {
  { T::on_i(g) } -> std::same_as<real>;
  { T::on_j(g) } -> std::same_as<real>;
  { T::on_i(l) } -> std::same_as<lane>;
  { T::on_j(l) } -> std::same_as<lane>;
};

/// Rolling model: constant directional torque (paper eq. 5), |tau_i| = mu_r F_n lever_i on each
/// body, along -omega_hat_i, the body's own spin (EDEM; LIGGGHTS' `cdt` turns the pair's torque
/// against the relative spin omega_i - omega_j, the same on a wall contact, not here).
/// \tparam Normal the NormalForceMeasure F_n (elastic_normal_force, eq. 5's F_n, the default;
///   total_normal_force)
/// \tparam Lever contact_point_lever (the default) or reduced_radius_lever
template <NormalForceMeasure Normal = elastic_normal_force, RollingLever Lever = contact_point_lever>
struct constant_torque {
  static constexpr std::size_t history_size = 0;

  template <class Geometry, class NormalState, class Result>
  [[gnu::always_inline]] static void torques(const auto& rolling_friction, const Geometry& g,
                                             const NormalState& ns, Result& r) {
    const auto force = Normal::of(ns);
    r.rolling_i = rolling_friction * force * Lever::on_i(g);
    r.rolling_j = rolling_friction * force * Lever::on_j(g);
  }
  /// Sets the rolling-torque magnitudes of both bodies in `r` [N m].
  void evaluate(const material::pair_constants& c, const contact_geometry& g, const normal_state& ns,
                contact_result& r) const {
    torques(c.rolling_friction, g, ns, r);
  }
  /// evaluate() on lane_width contacts.
  [[gnu::always_inline]] void evaluate_lanes(const constants_lanes& c, const geometry_lanes& g,
                                             const normal_lanes& ns, result_lanes& r) const {
    torques(c.rolling_friction, g, ns, r);
  }
};

/// The paper's rolling friction (eq. 5): mu_r F_n R_i with the elastic F_n and the contact point's lever.
using constant_torque_rolling = constant_torque<>;
/// LIGGGHTS 3.8 `rolling_friction cdt`'s magnitude: mu_r F_n R* with the elastic F_n.
using constant_torque_liggghts_cdt = constant_torque<elastic_normal_force, reduced_radius_lever>;

/// Rolling model: none.
struct no_rolling {
  static constexpr std::size_t history_size = 0;
  void evaluate(const material::pair_constants&, const contact_geometry&, const normal_state&,
                contact_result&) const {}
  void evaluate_lanes(const constants_lanes&, const geometry_lanes&, const normal_lanes&,
                      result_lanes& r) const {
    r.rolling_i = 0;
    r.rolling_j = 0;
  }
};

}  // namespace granulartriax::contact
