// SPDX-License-Identifier: MIT
// The paper's estimator: per particle, the mean of the Green strains of its elements.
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

/// Element-average estimator (paper §4.2): the Green strain E_e = 1/2 (F_e^T F_e - I) of every
/// kept element (constant-strain tetrahedron), then for each particle the mean of E_e over the
/// elements that have it as a node, unweighted (the paper) or weighted by reference volume.
/// E_e is quadratic in the nodal displacements, so random non-affine displacements bias it
/// upwards on the diagonal (see docs/strain.md); gradient_average is the less biased
/// alternative.
struct element_average {
  static constexpr std::string_view name = "element_average";
  element_weight weight = element_weight::unweighted;

  /// Per-particle strain of the configuration `current` [m] (node order of `mesh`). Throws
  /// config_error when `current` does not have one position per node.
  [[nodiscard]] particle_strain estimate(const delaunay_mesh& mesh, std::span<const vec3> current) const {
    return detail::per_particle_average(
        mesh, current, weight, "granulartriax::strain::element_average",
        [](const mat3& f) { return green_strain(f); }, [](const mat3& mean_e) { return mean_e; });
  }
};

static_assert(StrainEstimator<element_average>);

}  // namespace granulartriax::strain
