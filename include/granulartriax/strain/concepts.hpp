// SPDX-License-Identifier: MIT
// The StrainEstimator role as a C++20 concept.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/strain/delaunay_mesh.hpp>
#include <granulartriax/strain/particle_strain.hpp>

#include <concepts>
#include <span>
#include <string_view>

namespace granulartriax::strain {

/// StrainEstimator: turns a reference mesh and a current configuration into per-particle strain.
///
/// Requirements, for `const T est`, `const delaunay_mesh& mesh` and
/// `std::span<const vec3> current` (positions [m] in the mesh's node order, see
/// delaunay_mesh::match):
///  - `est.estimate(mesh, current)` returns a particle_strain in node order, with `elements[i]`
///    the number of kept elements used for particle i and `green[i]` NaN when it is 0;
///  - `T::name` is a `std::string_view` naming the estimator in outputs and messages.
/// Estimators are small value types holding their options; `estimate` does not modify them.
///
/// Models: element_average (mean of the element Green strains, the paper's estimator),
/// gradient_average (Green strain of the mean deformation gradient).
template <class T>
concept StrainEstimator = requires(const T est, const delaunay_mesh& mesh, std::span<const vec3> current) {
  { est.estimate(mesh, current) } -> std::same_as<particle_strain>;
  { T::name } -> std::convertible_to<std::string_view>;
};

}  // namespace granulartriax::strain
