// SPDX-License-Identifier: MIT
// The role of a bond law, as a C++20 concept, and the values it exchanges with the bond kernel.
#pragma once

#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>

#include <concepts>

namespace granulartriax::bond {

/// Geometry of one bond, set by the kernel before the law runs. The normal points from particle
/// j to particle i (as for contacts); the bond's contact point lies at x_i - lever_i n.
struct bond_geometry {
  vec3 normal = vec3::UnitX();  ///< unit vector from j to i [-]
  real length = 0;              ///< current centre distance |x_i - x_j| [m], > 0
  real rest_length = 0;         ///< centre distance at which the normal force vanishes [m]
  real lever_i = 0;             ///< centre of i to the contact point, length r_i / (r_i + r_j) [m]
  real lever_j = 0;             ///< centre of j to the contact point, length - lever_i [m]
};

/// What a bond law returns: the force on i (j receives the opposite) and the torques on both.
struct bond_result {
  vec3 force = vec3::Zero();     ///< on particle i [N]
  vec3 torque_i = vec3::Zero();  ///< [N m]
  vec3 torque_j = vec3::Zero();  ///< [N m]
};

/// BondLaw: the force of one bond from its geometry and the relative velocity of its contact
/// point.
/// Requirements:
///  - `law.validate()` throws config_error naming the offending parameter;
///  - `law.evaluate(bond_geometry g, vec3 v_rel, real dt, vec3& spring) -> bond_result`, where
///    `v_rel` is the velocity of i's contact point relative to j's [m/s] and `spring` is the
///    bond's tangential history [m], updated in place (a law without one leaves it alone).
/// The law is called once per bond and force evaluation, from several threads on different
/// bonds: `evaluate` must not modify the law.
/// Models: linear_bond.
template <class T>
concept BondLaw = requires(const T law, const bond_geometry& g, const vec3& v, real dt, vec3& spring) {
  law.validate();
  { law.evaluate(g, v, dt, spring) } -> std::same_as<bond_result>;
};

/// DescribedBondLaw: a BondLaw that names its parameters, as the triaxial protocol needs them
/// for its checkpoints (which refuse to resume with other values).
/// Requirement: `law.for_each_parameter(f)` calls `f(const char* name, real value)` for each
/// parameter, always in the same order. Models: linear_bond.
template <class T>
concept DescribedBondLaw = BondLaw<T> && requires(const T law) {
  law.for_each_parameter([](const char*, real) {});
};

/// bond_geometry of lane_width bonds, one per lane (core/lanes.hpp).
struct bond_geometry_lanes {
  lane3 normal;
  lane length, rest_length, lever_i, lever_j;
};

/// bond_result of lane_width bonds.
struct bond_result_lanes {
  lane3 force, torque_i, torque_j;
};

/// LaneBondLaw: a BondLaw that also evaluates lane_width bonds at once,
/// `law.evaluate_lanes(bond_geometry_lanes g, lane3 v_rel, real dt, lane3& spring)`, each lane
/// with the IEEE operations of `evaluate` in the same order (so that without fused multiply-adds
/// the results are evaluate's bit for bit). The bond kernel then runs it on lane_width bonds at a
/// time. Models: linear_bond.
template <class T>
concept LaneBondLaw = BondLaw<T> &&
    requires(const T law, const bond_geometry_lanes& g, const lane3& v, real dt, lane3& spring) {
  { law.evaluate_lanes(g, v, dt, spring) } -> std::same_as<bond_result_lanes>;
};

}  // namespace granulartriax::bond
