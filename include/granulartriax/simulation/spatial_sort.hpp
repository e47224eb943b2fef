// SPDX-License-Identifier: MIT
// spatial_sort: the order a simulation re-sorts its store into, so that neighbours sit close in
// memory (counting sorts by cell of the neighbour grid).
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/cell_grid.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace granulartriax::simulation {

/// The order: by (size class, cell) within each horizontal layer of the coarsest class's cells,
/// layer after layer. With one size class that is the cell order. With several (beads in a
/// membrane of small particles), a bead and the membrane particles it touches are at most a layer
/// apart in the store, and each thread's block of the store holds both classes. Sorted by
/// (size class, cell) alone, every bead-membrane contact joined the two ends of the store, one
/// thread got nearly all of those contacts, every load buffer was written over the whole store,
/// and 2 threads ran the confined specimen slower than 1; sorted by the coarsest class's cell
/// first, one thread ran 9 % slower than with either (bench/README.md, "What paid").
/// Its buffers are kept between calls, so a re-sort does not allocate once they reached size.
class spatial_sort {
public:
  /// The permutation new_to_old (new slot k holds old slot new_to_old[k]) of the `n` particles
  /// the grid was last built for.
  const std::vector<index_t>& order(const neighbour::cell_grid& grid, std::size_t n) {
    // Pass 1, key (level, cell): each size class contiguous and ordered in space.
    m_keys.resize(n);
    std::size_t key_count = 0;
    std::array<std::size_t, neighbour::cell_grid::max_levels> base{};
    for (int k = 0; k < grid.levels(); ++k) {
      base[k] = key_count;
      key_count += static_cast<std::size_t>(grid.level(k).cell_count());
    }
    for (std::size_t i = 0; i < n; ++i)
      m_keys[i] = base[grid.level_of(static_cast<index_t>(i))] + grid.cell_of(static_cast<index_t>(i));
    m_first_pass.resize(n);
    for (std::size_t i = 0; i < n; ++i) m_first_pass[i] = static_cast<index_t>(i);
    counting_sort(m_first_pass, key_count, m_permutation);
    // Pass 2 (several size classes), stable, key the layer of the coarsest class's cells.
    if (grid.levels() > 1) {
      for (std::size_t i = 0; i < n; ++i) m_keys[i] = grid.coarse_layer_of(static_cast<index_t>(i));
      m_first_pass.swap(m_permutation);
      counting_sort(m_first_pass, static_cast<std::size_t>(grid.level(grid.levels() - 1).dims[2]),
                    m_permutation);
    }
    return m_permutation;
  }

  /// The permutation the last order() gave.
  [[nodiscard]] const std::vector<index_t>& permutation() const noexcept { return m_permutation; }

private:
  /// The slots `order` stably sorted by m_keys (each below key_count), into `sorted`.
  void counting_sort(const std::vector<index_t>& order, std::size_t key_count, std::vector<index_t>& sorted) {
    m_count.assign(key_count + 1, 0);
    for (const index_t i : order) ++m_count[m_keys[i] + 1];
    for (std::size_t c = 1; c <= key_count; ++c) m_count[c] += m_count[c - 1];
    sorted.resize(order.size());
    for (const index_t i : order) sorted[m_count[m_keys[i]]++] = i;
  }

  std::vector<std::size_t> m_keys, m_count;
  std::vector<index_t> m_first_pass;
  std::vector<index_t> m_permutation;
};

}  // namespace granulartriax::simulation
