// SPDX-License-Identifier: MIT
// A contact law composed at compile time of normal, damping, tangential and rolling sub-models.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/damping/restitution_damping.hpp>
#include <granulartriax/contact/normal/hertz.hpp>
#include <granulartriax/contact/rolling/constant_torque.hpp>
#include <granulartriax/contact/tangential/mindlin_no_slip.hpp>

namespace granulartriax::contact {

namespace detail {
/// Whether each sub-model has the lane form of its evaluation (evaluate_lanes, coefficient_lanes).
template <class Normal, class Damping, class Tangential, class Rolling>
concept has_lane_forms = requires(const Normal n, const Damping d, const Tangential t, const Rolling r,
                                  const constants_lanes& c, const geometry_lanes& g, const normal_lanes& ns,
                                  const lane& s, const lane3& v, real dt, lane* h, result_lanes& res) {
  { n.evaluate_lanes(c, g) } -> std::same_as<normal_lanes>;
  { d.coefficient_lanes(c, s, s) } -> std::same_as<lane>;
  { t.evaluate_lanes(c, g, ns, v, dt, d, h) } -> std::same_as<lane3>;
  r.evaluate_lanes(c, g, ns, res);
};
}  // namespace detail

/// Contact law = normal + damping + tangential + rolling, each a value type chosen at compile
/// time (the roles of LAMMPS's granular sub-models). Evaluation order, fixed: geometry (given),
/// normal elastic force, normal damping, tangential (with its Coulomb limit), rolling.
/// \tparam Normal a NormalModel (hertz)
/// \tparam Damping a DampingModel (restitution_damping, no_damping)
/// \tparam Tangential a TangentialModel (mindlin<SlipRule, NormalForceMeasure>, no_tangential)
/// \tparam Rolling a RollingModel (constant_torque<NormalForceMeasure, Lever>, no_rolling)
template <NormalModel Normal, DampingModel Damping, class Tangential, RollingModel Rolling = no_rolling>
requires TangentialModel<Tangential, Damping>
struct contact_model {
  [[no_unique_address]] Normal normal{};
  [[no_unique_address]] Damping damping{};
  [[no_unique_address]] Tangential tangential{};
  [[no_unique_address]] Rolling rolling{};

  /// Reals of per-contact history: the sum over the sub-models, laid out in this order.
  static constexpr std::size_t history_size =
      Normal::history_size + Damping::history_size + Tangential::history_size + Rolling::history_size;
  static_assert(Normal::history_size == 0 && Damping::history_size == 0 && Rolling::history_size == 0,
                "contact_model: only the tangential sub-model may keep history in this version");

  /// Evaluates one contact. `v_rel` is the velocity of i relative to j at the contact point
  /// [m/s]; `history` points to `history_size` reals of this contact's history.
  /// Always inlined: in the pair loop, a call per contact costs about a tenth of the step.
  [[nodiscard, gnu::always_inline]] contact_result evaluate(const material::pair_constants& c,
                                                            const contact_geometry& g, const vec3& v_rel,
                                                            real dt, real* history) const {
    normal_state ns = normal.evaluate(c, g);
    const real v_n = v_rel.dot(g.normal);
    ns.total_force = ns.elastic_force - damping.coefficient(c, ns.stiffness, g.mass) * v_n;
    contact_result r;
    const vec3 v_t = v_rel - v_n * g.normal;
    const vec3 f_t = tangential.evaluate(c, g, ns, v_t, dt, damping, history);
    r.force = ns.total_force * g.normal + f_t;
    // The tangential force acts at the contact point: x_i - lever_i n on i, x_j + lever_j n on j.
    const vec3 n_x_ft = g.normal.cross(f_t);
    r.torque_i = -g.lever_i * n_x_ft;
    r.torque_j = -g.lever_j * n_x_ft;
    rolling.evaluate(c, g, ns, r);
    return r;
  }

  /// evaluate() on lane_width contacts at once, the same operations in each lane; `history`
  /// holds `history_size` lanes. Offered when every sub-model has a lane form (all of the
  /// library's do); pair_forces() then takes the contacts lane_width at a time.
  [[nodiscard, gnu::always_inline]] result_lanes
  evaluate_lanes(const constants_lanes& c, const geometry_lanes& g, const lane3& v_rel, real dt,
                 lane* history) const requires detail::has_lane_forms<Normal, Damping, Tangential, Rolling> {
    normal_lanes ns = normal.evaluate_lanes(c, g);
    const lane v_n = dot(v_rel, g.normal);
    ns.total_force = ns.elastic_force - damping.coefficient_lanes(c, ns.stiffness, g.mass) * v_n;
    result_lanes r;
    const lane3 v_t = v_rel - v_n * g.normal;
    const lane3 f_t = tangential.evaluate_lanes(c, g, ns, v_t, dt, damping, history);
    r.force = ns.total_force * g.normal + f_t;
    const lane3 n_x_ft = cross(g.normal, f_t);
    r.torque_i = (-g.lever_i) * n_x_ft;
    r.torque_j = (-g.lever_j) * n_x_ft;
    rolling.evaluate_lanes(c, g, ns, r);
    return r;
  }
};

/// The paper's law (eq. 1-5): Hertz, restitution damping, Mindlin no-slip, constant-torque rolling.
using hertz_mindlin_rolling =
    contact_model<hertz, restitution_damping, mindlin_no_slip, constant_torque_rolling>;

/// LIGGGHTS 3.8's `model hertz tangential history rolling_friction cdt` (with its default
/// tangential damping), for reproducing a LIGGGHTS run: docs/contact-model.md, "Variants".
using liggghts_hertz_history_cdt =
    contact_model<hertz, restitution_damping, mindlin_liggghts_history, constant_torque_liggghts_cdt>;

static_assert(NormalModel<hertz>);
static_assert(DampingModel<restitution_damping> && DampingModel<no_damping>);
static_assert(TangentialModel<mindlin_no_slip, restitution_damping> &&
              TangentialModel<mindlin_liggghts_history, restitution_damping> &&
              TangentialModel<mindlin<total_cap_elastic_share>, restitution_damping> &&
              TangentialModel<no_tangential, restitution_damping>);
static_assert(RollingModel<constant_torque_rolling> && RollingModel<constant_torque_liggghts_cdt> &&
              RollingModel<constant_torque<total_normal_force>> && RollingModel<no_rolling>);
static_assert(LaneContactLaw<hertz_mindlin_rolling> && LaneContactLaw<liggghts_hertz_history_cdt>);

}  // namespace granulartriax::contact
