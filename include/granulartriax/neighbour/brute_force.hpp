// SPDX-License-Identifier: MIT
// O(N^2) neighbour oracle for tests: every pair closer than r_i + r_j + skin.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <utility>
#include <vector>

namespace granulartriax::neighbour {

/// All pairs (i, j), i < j, with |x_i - x_j| < r_i + r_j + skin, in lexicographic order.
inline std::vector<std::pair<index_t, index_t>> brute_force_pairs(const storage::particle_store& s,
                                                                  real skin) {
  std::vector<std::pair<index_t, index_t>> out;
  for (index_t i = 0; i < s.size(); ++i)
    for (index_t j = i + 1; j < s.size(); ++j) {
      const real cut = s.radius[i] + s.radius[j] + skin;
      if ((s.position(i) - s.position(j)).squaredNorm() < cut * cut) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace granulartriax::neighbour
