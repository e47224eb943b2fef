// SPDX-License-Identifier: MIT
// Per particle, the Green strain of the mean deformation gradient of its elements.
#pragma once

#ifndef GRANULARTRIAX_STRAIN_PUBLIC_HEADER
#define GRANULARTRIAX_STRAIN_PUBLIC_HEADER
#endif
#include <granulartriax/strain/detail/per_particle_average.hpp>

#include <granulartriax/core/types.hpp>
#include <granulartriax/strain/concepts.hpp>
#include <granulartriax/strain/delaunay_mesh.hpp>
#include <granulartriax/strain/green_strain.hpp>
#include <granulartriax/strain/particle_strain.hpp>

#include <span>
#include <string_view>

namespace granulartriax::strain {

/// Gradient-average estimator: for each particle the mean F_p of the deformation gradients F_e
/// of the kept elements that have it as a node (unweighted or weighted by reference volume),
/// then E_p = 1/2 (F_p^T F_p - I). F_e is linear in the nodal displacements, so zero-mean
/// non-affine displacements largely cancel in F_p before the quadratic step; for a homogeneous
/// deformation it gives the same exact E as element_average.
struct gradient_average {
  static constexpr std::string_view name = "gradient_average";
  element_weight weight = element_weight::unweighted;

  /// Per-particle strain of the configuration `current` [m] (node order of `mesh`). Throws
  /// config_error when `current` does not have one position per node.
  [[nodiscard]] particle_strain estimate(const delaunay_mesh& mesh, std::span<const vec3> current) const {
    return detail::per_particle_average(
        mesh, current, weight, "granulartriax::strain::gradient_average", [](const mat3& f) { return f; },
        [](const mat3& mean_f) { return green_strain(mean_f); });
  }
};

static_assert(StrainEstimator<gradient_average>);

}  // namespace granulartriax::strain
