// SPDX-License-Identifier: MIT
// Half Verlet list in CSR form with a skin, and per-pair contact history carried over rebuilds.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/cell_grid.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace granulartriax::neighbour {

/// Half neighbour list: row i holds the j found from i (each pair once), with every pair whose
/// centres are closer than r_i + r_j + skin at build time. Rebuilt when a particle has moved more
/// than skin / 2 since the last build, which guarantees no contact is missed in between.
/// Contact history lives in `history`, `history_size` reals per entry, parallel to `neighbours`;
/// a rebuild (also after a re-sort of the store) carries it over pair by pair.
class verlet_list {
public:
  std::vector<index_t> offsets;     ///< size n+1; row i is neighbours[offsets[i] .. offsets[i+1])
  std::vector<index_t> neighbours;  ///< j of each entry
  std::vector<real> history;        ///< history_size reals per entry, oriented from row owner i to j

  verlet_list() = default;
  /// \param skin extra distance [m] beyond contact kept in the list; \param history_size reals of
  /// history per pair (the contact law's history_size).
  verlet_list(real skin, std::size_t history_size) : m_skin(skin), m_history_size(history_size) {}

  [[nodiscard]] real skin() const noexcept { return m_skin; }
  [[nodiscard]] std::size_t history_size() const noexcept { return m_history_size; }
  [[nodiscard]] std::size_t size() const noexcept { return neighbours.size(); }
  [[nodiscard]] std::size_t rebuilds() const noexcept { return m_rebuilds; }
  [[nodiscard]] const cell_grid& grid() const noexcept { return m_grid; }

  /// Whether some particle moved more than skin/2 since the last build (or none was done).
  [[nodiscard]] bool needs_rebuild(const storage::particle_store& s) const {
    if (m_x0.size() != s.size()) return true;
    const real limit2 = 0.25 * m_skin * m_skin;
    const real* x = s.position.x.data();
    const real* y = s.position.y.data();
    const real* z = s.position.z.data();
    const std::size_t n = s.size();
    // Counting the particles beyond the limit is an integer sum, which the compiler vectorises
    // (a floating-point max is not reassociated).
    std::size_t beyond = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const real dx = x[i] - m_x0[i], dy = y[i] - m_y0[i], dz = z[i] - m_z0[i];
      beyond += dx * dx + dy * dy + dz * dz > limit2;
    }
    return beyond > 0;
  }

  /// Rebuilds from the current positions. `new_to_old`, when not null, is the permutation the
  /// store went through since the previous build (slot k now holds old slot new_to_old[k]), so
  /// that history is matched to the right pairs.
  void build(const storage::particle_store& s, const std::vector<index_t>* new_to_old = nullptr) {
    std::swap(m_old_offsets, offsets);
    std::swap(m_old_neighbours, neighbours);
    std::swap(m_old_history, history);
    const bool carry = m_old_offsets.size() == s.size() + 1 && m_history_size > 0;

    m_grid.build(s, m_skin);
    const std::size_t n = s.size();
    offsets.resize(n + 1);
    neighbours.clear();
    const real* px = s.position.x.data();
    const real* py = s.position.y.data();
    const real* pz = s.position.z.data();
    const real* rad = s.radius.data();
    for (std::size_t i = 0; i < n; ++i) {
      offsets[i] = static_cast<index_t>(neighbours.size());
      const auto ii = static_cast<index_t>(i);
      m_grid.for_each_candidate(s, ii, m_skin, [&](index_t j) {
        const real dx = px[i] - px[j], dy = py[i] - py[j], dz = pz[i] - pz[j];
        const real cut = rad[i] + rad[j] + m_skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut) neighbours.push_back(j);
      });
      // Sorted rows: deterministic, and cache-friendlier gathers of j.
      std::sort(neighbours.begin() + offsets[i], neighbours.end());
    }
    offsets[n] = static_cast<index_t>(neighbours.size());

    history.assign(neighbours.size() * m_history_size, 0.0);
    if (carry) {
      for (std::size_t i = 0; i < n; ++i)
        for (index_t k = offsets[i]; k < offsets[i + 1]; ++k) {
          const index_t j = neighbours[k];
          const index_t oi = new_to_old ? (*new_to_old)[i] : static_cast<index_t>(i);
          const index_t oj = new_to_old ? (*new_to_old)[j] : j;
          carry_over(oi, oj, &history[k * m_history_size]);
        }
    }
    m_x0.assign(s.position.x.begin(), s.position.x.end());
    m_y0.assign(s.position.y.begin(), s.position.y.end());
    m_z0.assign(s.position.z.begin(), s.position.z.end());
    ++m_rebuilds;
  }

private:
  /// Copies the old history of pair (oi, oj), in old indices, into `dst`, oriented from oi to oj.
  void carry_over(index_t oi, index_t oj, real* dst) const {
    const std::size_t h = m_history_size;
    for (index_t k = m_old_offsets[oi]; k < m_old_offsets[oi + 1]; ++k)
      if (m_old_neighbours[k] == oj) {
        std::copy_n(&m_old_history[k * h], h, dst);
        return;
      }
    // Stored the other way round: the history (a relative displacement) changes sign.
    for (index_t k = m_old_offsets[oj]; k < m_old_offsets[oj + 1]; ++k)
      if (m_old_neighbours[k] == oi) {
        for (std::size_t c = 0; c < h; ++c) dst[c] = -m_old_history[k * h + c];
        return;
      }
  }

  real m_skin = 0;
  std::size_t m_history_size = 0;
  std::size_t m_rebuilds = 0;
  cell_grid m_grid;
  std::vector<index_t> m_old_offsets, m_old_neighbours;
  std::vector<real> m_old_history;
  std::vector<real> m_x0, m_y0, m_z0;
};

} // namespace granulartriax::neighbour
