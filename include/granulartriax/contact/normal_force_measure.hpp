// SPDX-License-Identifier: MIT
// Which normal force a Coulomb limit or a rolling torque is proportional to.
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/core/values.hpp>

#include <concepts>

namespace granulartriax::contact {

/// The elastic normal force F_n of eq. 1 [N], >= 0: what the paper's eq. 5 and EDEM's manual call
/// F_n ("force due to normal stiffness"; the damping force is F_n^d). With it the friction impulse
/// of a contact in gross sliding is exactly mu_s times the normal impulse, since the damping
/// force's impulse, the integral of eta(delta) d delta over a closed loop in delta, vanishes.
struct elastic_normal_force {
  template <class NormalState>
  [[nodiscard, gnu::always_inline]] static auto of(const NormalState& ns) {
    return ns.elastic_force;
  }
};

/// |F_n + F_n^d| [N], the magnitude of the elastic plus damping normal force: what LIGGGHTS'
/// `tangential history` caps the tangential force with. Near the end of an impact the damping
/// makes the sum briefly tensile, and its magnitude then still counts.
struct total_normal_force {
  template <class NormalState>
  [[nodiscard, gnu::always_inline]] static auto of(const NormalState& ns) {
    return magnitude(ns.total_force);
  }
};

/// NormalForceMeasure: `T::of(normal_state)` -> real and `T::of(normal_lanes)` -> lane, >= 0.
/// Models: elastic_normal_force, total_normal_force.
template <class T>
concept NormalForceMeasure = requires(const normal_state& s, const normal_lanes& l) {
  { T::of(s) } -> std::same_as<real>;
  { T::of(l) } -> std::same_as<lane>;
};

static_assert(NormalForceMeasure<elastic_normal_force> && NormalForceMeasure<total_normal_force>);

}  // namespace granulartriax::contact
