// SPDX-License-Identifier: MIT
// The roles a contact law is composed of, as C++20 concepts.
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/material/material_table.hpp>

#include <concepts>
#include <cstddef>

namespace granulartriax::contact {

/// NormalModel: the elastic normal force of a contact.
/// Requirements: `T::history_size` (number of reals of per-contact history it keeps);
/// `m.evaluate(pair_constants, contact_geometry) -> normal_state` filling the elastic force
/// [N], the stiffness [N/m] and the contact radius sqrt(R* delta) [m].
/// Models: hertz.
template <class T>
concept NormalModel = requires(const T m, const material::pair_constants& c, const contact_geometry& g) {
  { T::history_size } -> std::convertible_to<std::size_t>;
  { m.evaluate(c, g) } -> std::same_as<normal_state>;
};

/// DampingModel: a viscous coefficient eta [N s/m] for a contact of stiffness S [N/m] and
/// effective mass m* [kg]; the damping force is -eta v.
/// Models: restitution_damping, no_damping.
template <class T>
concept DampingModel = requires(const T m, const material::pair_constants& c, real s) {
  { T::history_size } -> std::convertible_to<std::size_t>;
  { m.coefficient(c, s, s) } -> std::convertible_to<real>;
};

/// TangentialModel: the tangential force on i [N] from the tangential relative velocity, with
/// `T::history_size` reals of per-contact history updated in place; uses the damping model.
/// Models: mindlin<SlipRule, NormalForceMeasure> (mindlin_no_slip, mindlin_liggghts_history), no_tangential.
template <class T, class Damping>
concept TangentialModel = DampingModel<Damping> &&
    requires(const T m, const material::pair_constants& c, const contact_geometry& g, const normal_state& ns,
             const vec3& v, real dt, const Damping& d, real* h) {
  { T::history_size } -> std::convertible_to<std::size_t>;
  { m.evaluate(c, g, ns, v, dt, d, h) } -> std::convertible_to<vec3>;
};

/// RollingModel: sets the rolling-torque magnitudes of a contact_result.
/// Models: constant_torque<NormalForceMeasure, Lever> (constant_torque_rolling,
/// constant_torque_liggghts_cdt), no_rolling.
template <class T>
concept RollingModel = requires(const T m, const material::pair_constants& c, const contact_geometry& g,
                                const normal_state& ns, contact_result& r) {
  { T::history_size } -> std::convertible_to<std::size_t>;
  m.evaluate(c, g, ns, r);
};

/// ContactLaw: evaluates one contact from its geometry and relative velocity.
/// Requirements: `T::history_size`; `law.evaluate(pair_constants, contact_geometry, v_rel, dt,
/// history) -> contact_result`. Models: contact_model<...>.
template <class T>
concept ContactLaw = requires(const T law, const material::pair_constants& c, const contact_geometry& g,
                              const vec3& v, real dt, real* h) {
  { T::history_size } -> std::convertible_to<std::size_t>;
  { law.evaluate(c, g, v, dt, h) } -> std::same_as<contact_result>;
};

/// LaneContactLaw: a ContactLaw that also evaluates lane_width contacts at once,
/// `law.evaluate_lanes(constants_lanes, geometry_lanes, v_rel, dt, history) -> result_lanes` with
/// `history` pointing to `history_size` lanes, each lane as evaluate() would give it.
/// Models: contact_model<...> of sub-models that all have lane forms.
template <class T>
concept LaneContactLaw = ContactLaw<T> &&
    requires(const T law, const constants_lanes& c, const geometry_lanes& g, const lane3& v, real dt,
             lane* h) {
  { law.evaluate_lanes(c, g, v, dt, h) } -> std::same_as<result_lanes>;
};

}  // namespace granulartriax::contact
