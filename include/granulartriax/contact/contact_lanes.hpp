// SPDX-License-Identifier: MIT
// What the sub-models of a contact law exchange when they evaluate lane_width contacts at once:
// contact_state.hpp's structs with one lane per contact (core/lanes.hpp).
#pragma once

#include <granulartriax/core/lanes.hpp>

namespace granulartriax::contact {

/// The pair constants of lane_width contacts (material::pair_constants, one lane each).
struct constants_lanes {
  lane effective_youngs;  ///< E* [Pa]
  lane effective_shear;   ///< G* [Pa]
  lane beta;              ///< [-], <= 0
  lane static_friction;   ///< mu_s [-]
  lane rolling_friction;  ///< mu_r [-]
};

/// contact_geometry of lane_width contacts.
struct geometry_lanes {
  lane3 normal;  ///< unit normal, from j to i [-]
  lane overlap;  ///< [m]
  lane radius;   ///< R* [m]
  lane mass;     ///< m* [kg]
  lane lever_i;  ///< [m]
  lane lever_j;  ///< [m]
};

/// normal_state of lane_width contacts.
struct normal_lanes {
  lane elastic_force;   ///< [N]
  lane stiffness;       ///< [N/m]
  lane contact_radius;  ///< [m]
  lane total_force;     ///< [N]
};

/// contact_result of lane_width contacts.
struct result_lanes {
  lane3 force;     ///< on body i [N]
  lane3 torque_i;  ///< [N m]
  lane3 torque_j;  ///< [N m]
  lane rolling_i;  ///< [N m]
  lane rolling_j;  ///< [N m]
};

}  // namespace granulartriax::contact
