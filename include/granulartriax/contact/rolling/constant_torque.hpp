// SPDX-License-Identifier: MIT
// Rolling friction as a constant directional torque (paper eq. 5, EDEM's "type A" model).
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/material/material_table.hpp>

#include <cstddef>

namespace granulartriax::contact {

/// Magnitude of the rolling-friction torque on one body, |tau| = mu_r |F_n| R_i [N m]
/// (paper eq. 5). The torque acts along -omega_hat_i, the body's own spin direction; the
/// integrator applies it so that it never reverses the spin within one step.
/// \param rolling_friction mu_r [-] \param normal_force |F_n| [N] \param lever R_i [m]
template <class Scalar>
constexpr Scalar constant_torque_magnitude(Scalar rolling_friction, Scalar normal_force,
                                           Scalar lever) {
  return rolling_friction * (normal_force < 0 ? -normal_force : normal_force) * lever;
}

/// Rolling model: constant directional torque (paper eq. 5).
struct constant_torque_rolling {
  static constexpr std::size_t history_size = 0;
  /// Sets the rolling-torque magnitudes of both bodies in `r` [N m].
  void evaluate(const material::pair_constants& c, const contact_geometry& g,
                const normal_state& ns, contact_result& r) const {
    r.rolling_i = constant_torque_magnitude(c.rolling_friction, ns.total_force, g.lever_i);
    r.rolling_j = constant_torque_magnitude(c.rolling_friction, ns.total_force, g.lever_j);
  }
  /// evaluate() on lane_width contacts (|F_n| as the scalar form takes it, -0 kept as -0).
  [[gnu::always_inline]] void evaluate_lanes(const constants_lanes& c, const geometry_lanes& g,
                                             const normal_lanes& ns, result_lanes& r) const {
    const lane magnitude = select(ns.total_force < 0, -ns.total_force, ns.total_force);
    r.rolling_i = c.rolling_friction * magnitude * g.lever_i;
    r.rolling_j = c.rolling_friction * magnitude * g.lever_j;
  }
};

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

} // namespace granulartriax::contact
