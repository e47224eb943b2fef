// SPDX-License-Identifier: MIT
// What the sub-models of a contact law exchange while one contact is evaluated.
#pragma once

#include <granulartriax/core/types.hpp>

namespace granulartriax::contact {

/// Geometry and inertia of one contact, set before the sub-models run.
/// The normal points from body j to body i; the contact point lies at x_i - lever_i n.
struct contact_geometry {
  vec3 normal;       ///< unit normal, from j to i [-]
  real overlap = 0;  ///< delta_n = r_i + r_j - |x_i - x_j| > 0 [m]
  real radius = 0;   ///< R* = r_i r_j / (r_i + r_j), r_i for a wall [m]
  real mass = 0;     ///< m* = m_i m_j / (m_i + m_j), m_i for a wall [kg]
  real lever_i = 0;  ///< distance from the centre of i to the contact point [m]
  real lever_j = 0;  ///< distance from the centre of j to the contact point (0 for a wall) [m]
};

/// Normal part of a contact, produced by the normal and damping models.
struct normal_state {
  real elastic_force = 0;   ///< elastic normal force magnitude [N] (eq. 1)
  real stiffness = 0;       ///< S_n = dF_n/d delta [N/m]
  real contact_radius = 0;  ///< a = sqrt(R* delta) [m]
  real total_force = 0;     ///< elastic plus damping, along the normal [N]; may be < 0 briefly
};

/// Result of one contact: force on i (j receives the opposite), torques on both bodies, and the
/// magnitudes of the rolling-friction torques, which act along -omega_hat of each body (eq. 5).
struct contact_result {
  vec3 force = vec3::Zero();     ///< on body i [N]
  vec3 torque_i = vec3::Zero();  ///< [N m]
  vec3 torque_j = vec3::Zero();  ///< [N m]
  real rolling_i = 0;            ///< |tau_roll| on i [N m]
  real rolling_j = 0;            ///< |tau_roll| on j [N m]
};

}  // namespace granulartriax::contact
