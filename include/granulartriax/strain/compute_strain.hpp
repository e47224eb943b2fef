// SPDX-License-Identifier: MIT
// One call from two configurations (matched by particle id) to per-particle Green strain.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/strain/concepts.hpp>
#include <granulartriax/strain/delaunay_mesh.hpp>
#include <granulartriax/strain/element_average.hpp>
#include <granulartriax/strain/particle_strain.hpp>

#include <span>
#include <vector>

namespace granulartriax::strain {

/// Per-particle Green strain of the current configuration relative to the reference one, by the
/// estimator `est` (element_average, the paper's, by default) on the Delaunay mesh of the
/// reference centres. Rows are matched by id, in any order. The result is in reference row
/// order. To evaluate many configurations against one reference, build the delaunay_mesh once
/// and call `est.estimate(mesh, mesh.match(ids, x))` per configuration instead.
/// Throws config_error as delaunay_mesh and delaunay_mesh::match do.
/// \tparam Estimator a StrainEstimator
template <StrainEstimator Estimator = element_average>
[[nodiscard]] particle_strain
compute_strain(std::span<const particle_id> reference_ids, std::span<const vec3> reference,
               std::span<const particle_id> current_ids, std::span<const vec3> current,
               const Estimator& est = {}, const mesh_options& options = {}) {
  const delaunay_mesh mesh(reference_ids, reference, options);
  const std::vector<vec3> x = mesh.match(current_ids, current);
  return est.estimate(mesh, x);
}

/// compute_strain on two particle snapshots (only id and position are used).
/// \tparam Estimator a StrainEstimator
template <StrainEstimator Estimator = element_average>
[[nodiscard]] particle_strain compute_strain(const io::snapshot& reference, const io::snapshot& current,
                                             const Estimator& est = {}, const mesh_options& options = {}) {
  return compute_strain(std::span<const particle_id>(reference.id), std::span<const vec3>(reference.position),
                        std::span<const particle_id>(current.id), std::span<const vec3>(current.position),
                        est, options);
}

}  // namespace granulartriax::strain
