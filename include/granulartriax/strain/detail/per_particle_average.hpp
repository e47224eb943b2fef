// SPDX-License-Identifier: MIT
// The loop shared by the estimators: a weighted average over the elements around each node.
#pragma once

#ifndef GRANULARTRIAX_STRAIN_PUBLIC_HEADER
#error                                                                                                       \
    "granulartriax/strain/detail/per_particle_average.hpp is internal: include <granulartriax/strain/strain.hpp>"
#endif
// IWYU pragma: private, include <granulartriax/strain/strain.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/strain/delaunay_mesh.hpp>
#include <granulartriax/strain/particle_strain.hpp>

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace granulartriax::strain::detail {

/// For every node, the `weight`-weighted mean over the kept elements that have it as a node of
/// `of_element(F_e)` (F_e the element's deformation gradient), passed through `finish`. One pass
/// over the elements and one over the nodes: linear in the size of the mesh.
template <class OfElement, class Finish>
particle_strain per_particle_average(const delaunay_mesh& mesh, std::span<const vec3> current,
                                     element_weight weight, std::string_view who, OfElement&& of_element,
                                     Finish&& finish) {
  const std::size_t n = mesh.num_nodes();
  if (current.size() != n)
    throw config_error(std::string(who) + ": " + std::to_string(current.size()) +
                       " current positions for a mesh of " + std::to_string(n) +
                       " nodes (rearrange them with delaunay_mesh::match)");
  // The sums accumulate in out.green; the weights need their own array only when they are not
  // the element counts (every array here is written once, and fresh memory is not free).
  const bool by_volume = weight == element_weight::volume;
  particle_strain out;
  out.id.assign(mesh.ids().begin(), mesh.ids().end());
  out.elements.assign(n, 0);
  out.green.assign(n, mat3::Zero());
  std::vector<real> weight_sum(by_volume ? n : 0, 0);
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const auto& nodes = mesh.nodes(e);
    if (by_volume) {
      const real w = mesh.volume(e);
      const mat3 value = w * of_element(mesh.deformation_gradient(e, current));
      for (const index_t k : nodes) {
        out.green[k] += value;
        weight_sum[k] += w;
        ++out.elements[k];
      }
    } else {
      const mat3 value = of_element(mesh.deformation_gradient(e, current));
      for (const index_t k : nodes) {
        out.green[k] += value;
        ++out.elements[k];
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    out.green[k] = out.elements[k] == 0
                       ? mat3::Constant(std::numeric_limits<real>::quiet_NaN())
                       : finish(mat3(out.green[k] / (by_volume ? weight_sum[k] : real(out.elements[k]))));
  return out;
}

}  // namespace granulartriax::strain::detail
