// SPDX-License-Identifier: MIT
// Radial force balance of the membrane: contact push against confinement and bond pull.
#pragma once

#include <granulartriax/analysis/specimen_axis.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

namespace granulartriax::analysis {

/// Sum over k of forces[k] . e_r(points[k]): the outward radial part of forces applied at
/// points [N], e_r the outward horizontal unit vector about `axis` at the point of application.
/// Throws config_error when the sizes differ or a value is not finite.
[[nodiscard]] inline real radial_outward_sum(std::span<const vec3> points, std::span<const vec3> forces,
                                             const specimen_axis& axis) {
  if (points.size() != forces.size())
    throw config_error("granulartriax::analysis::radial_outward_sum: " + std::to_string(points.size()) +
                       " points but " + std::to_string(forces.size()) + " forces");
  real sum = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!points[k].allFinite() || !forces[k].allFinite())
      throw config_error("granulartriax::analysis::radial_outward_sum: entry " + std::to_string(k) +
                         " has a non-finite point or force");
    sum += forces[k].dot(axis.radial_unit(points[k]));
  }
  return sum;
}

/// The membrane's radial force balance (docs/pressure.md). In equilibrium the specimen pushes
/// the membrane out as hard as the confinement and the stretched bonds pull it in:
///   contact_outward = confinement_inward + bond_inward (+ what the clamped end rings carry,
///   + the membrane's inertia while it moves).
/// All three are sums of radial components [N], the contacts outward positive, the other two
/// inward positive, so that each is positive in a confined test.
struct radial_force_balance {
  /// Sum over the membrane–specimen contacts of (force on the membrane) . e_r at the contact point [N].
  real contact_outward = 0;
  /// Sum over the membrane particles of -(applied confinement force) . e_r [N], when known.
  std::optional<real> confinement_inward;
  /// Sum over the membrane particles of -(bond forces) . e_r [N], when known.
  std::optional<real> bond_inward;

  /// contact_outward - confinement_inward - bond_inward [N] (a missing bond term counts as 0, and
  /// the residual then includes it); empty without the confinement term.
  [[nodiscard]] std::optional<real> residual() const {
    if (!confinement_inward) return std::nullopt;
    return contact_outward - *confinement_inward - bond_inward.value_or(0);
  }
  /// residual() / (confinement_inward + bond_inward) [-]; empty without the confinement term or
  /// when the applied inward force is zero.
  [[nodiscard]] std::optional<real> relative_residual() const {
    const auto r = residual();
    if (!r) return std::nullopt;
    const real applied = *confinement_inward + bond_inward.value_or(0);
    if (applied == 0) return std::nullopt;
    return *r / applied;
  }
};

/// The balance of the membrane–specimen contacts (`points`, `forces` on the membrane, as for
/// reconstruct_membrane_pressure) against the optional applied terms, each inward positive [N].
/// Throws config_error as radial_outward_sum does, or when a given term is not finite.
[[nodiscard]] inline radial_force_balance
make_radial_force_balance(std::span<const vec3> points, std::span<const vec3> forces,
                          const specimen_axis& axis, std::optional<real> confinement_inward = {},
                          std::optional<real> bond_inward = {}) {
  if ((confinement_inward && !std::isfinite(*confinement_inward)) ||
      (bond_inward && !std::isfinite(*bond_inward)))
    throw config_error(
        "granulartriax::analysis::make_radial_force_balance: the confinement and bond terms must be finite");
  radial_force_balance b;
  b.contact_outward = radial_outward_sum(points, forces, axis);
  b.confinement_inward = confinement_inward;
  b.bond_inward = bond_inward;
  return b;
}

}  // namespace granulartriax::analysis
