// SPDX-License-Identifier: MIT
// Hertz normal force between elastic spheres (paper eq. 1).
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/material/material_table.hpp>

#include <cmath>
#include <cstddef>

namespace granulartriax::contact {

/// Hertz elastic normal force F_n = 4/3 E* sqrt(R*) delta^(3/2) [N] (paper eq. 1).
/// \param effective_youngs E* [Pa] \param radius R* [m] \param overlap delta_n [m]
template <class Scalar>
constexpr Scalar hertz_force(Scalar effective_youngs, Scalar radius, Scalar overlap) {
  using std::sqrt;
  return Scalar(4) / Scalar(3) * effective_youngs * sqrt(radius) * overlap * sqrt(overlap);
}

/// Hertz normal stiffness S_n = dF_n/d delta = 2 E* sqrt(R* delta) [N/m].
template <class Scalar>
constexpr Scalar hertz_stiffness(Scalar effective_youngs, Scalar radius, Scalar overlap) {
  using std::sqrt;
  return Scalar(2) * effective_youngs * sqrt(radius * overlap);
}

/// Normal model: Hertz (no cohesion, acts only in contact, no history).
struct hertz {
  static constexpr std::size_t history_size = 0;
  static constexpr bool is_cohesive = false;
  static constexpr bool acts_beyond_contact = false;

  [[nodiscard]] normal_state evaluate(const material::pair_constants& c, const contact_geometry& g) const {
    normal_state s;
    s.contact_radius = std::sqrt(g.radius * g.overlap);
    s.stiffness = 2 * c.effective_youngs * s.contact_radius;
    // F = 4/3 E* sqrt(R*) delta^(3/2) = 2/3 S_n delta.
    s.elastic_force = real(2) / 3 * s.stiffness * g.overlap;
    s.total_force = s.elastic_force;
    return s;
  }

  /// evaluate() on lane_width contacts, the same operations in each lane.
  [[nodiscard, gnu::always_inline]] normal_lanes evaluate_lanes(const constants_lanes& c,
                                                                const geometry_lanes& g) const {
    normal_lanes s;
    s.contact_radius = sqrt(g.radius * g.overlap);
    s.stiffness = 2 * c.effective_youngs * s.contact_radius;
    s.elastic_force = lane(real(2) / 3) * s.stiffness * g.overlap;
    s.total_force = s.elastic_force;
    return s;
  }
};

}  // namespace granulartriax::contact
