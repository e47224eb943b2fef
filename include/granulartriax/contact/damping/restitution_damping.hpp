// SPDX-License-Identifier: MIT
// Viscous damping that reproduces a coefficient of restitution (paper eq. 3-4; Tsuji 1992, EDEM).
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/material/material_table.hpp>

#include <cmath>
#include <cstddef>

namespace granulartriax::contact {

/// Damping coefficient eta = -2 sqrt(5/6) beta sqrt(S m*) [N s/m], >= 0, with
/// beta = ln e / sqrt(ln^2 e + pi^2) <= 0. The damping force is -eta v_rel (paper eq. 3 with
/// S = S_n, eq. 4 with S = S_t), so it always opposes the relative velocity.
/// \param beta [-] \param stiffness S_n or S_t [N/m] \param mass m* [kg]
template <class Scalar>
constexpr Scalar restitution_damping_coefficient(Scalar beta, Scalar stiffness, Scalar mass) {
  using std::sqrt;
  // 2 sqrt(5/6) = 1.8257418583505538
  return Scalar(-1.8257418583505537) * beta * sqrt(stiffness * mass);
}

/// Damping model: restitution-based, normal and tangential (paper eq. 3-4).
struct restitution_damping {
  static constexpr std::size_t history_size = 0;
  /// eta [N s/m] for a contact of stiffness S [N/m] between bodies of effective mass m* [kg].
  [[nodiscard]] real coefficient(const material::pair_constants& c, real stiffness, real mass) const {
    return restitution_damping_coefficient(c.beta, stiffness, mass);
  }
  /// coefficient() of lane_width contacts.
  [[nodiscard, gnu::always_inline]] lane coefficient_lanes(const constants_lanes& c, const lane& stiffness,
                                                           const lane& mass) const {
    return restitution_damping_coefficient(c.beta, stiffness, mass);
  }
};

/// Damping model: none (elastic contacts whatever the restitution in the table).
struct no_damping {
  static constexpr std::size_t history_size = 0;
  [[nodiscard]] real coefficient(const material::pair_constants&, real, real) const { return 0; }
  [[nodiscard]] lane coefficient_lanes(const constants_lanes&, const lane&, const lane&) const { return 0; }
};

}  // namespace granulartriax::contact
