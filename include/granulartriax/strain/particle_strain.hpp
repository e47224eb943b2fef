// SPDX-License-Identifier: MIT
// Per-particle strain estimates: the Green strain of each particle and how many elements gave it.
#pragma once

#include <granulartriax/core/types.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace granulartriax::strain {

/// Weight of an element in a per-particle average.
enum class element_weight {
  unweighted,  ///< every element counts once (the paper's estimator)
  volume,      ///< each element counts by its reference volume [m^3]
};

/// The per-particle result of a strain estimator, in the node order of the mesh (the order of the
/// reference configuration). A particle that belongs to no kept element has elements[i] == 0 and
/// a green[i] full of NaN: it is flagged, never reported as zero strain.
struct particle_strain {
  std::vector<particle_id> id;          ///< the particle's id
  std::vector<mat3> green;              ///< Green strain E [-], NaN when elements == 0
  std::vector<std::uint32_t> elements;  ///< number of kept elements that have the particle as a node

  [[nodiscard]] std::size_t size() const { return id.size(); }
  /// True when particle i has an estimate (at least one element).
  [[nodiscard]] bool has_strain(std::size_t i) const { return elements[i] > 0; }
  /// Number of particles without an estimate.
  [[nodiscard]] std::size_t num_flagged() const {
    std::size_t n = 0;
    for (const auto e : elements) n += e == 0 ? 1 : 0;
    return n;
  }
};

}  // namespace granulartriax::strain
