// SPDX-License-Identifier: MIT
// Hierarchical linked-cell grid: particles binned by size class, one grid per class, so that a
// size ratio of 10 (0.5 mm membrane particles beside 5 mm beads) never scans thousands of cells.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace granulartriax::neighbour {

/// Cells of one size class: a counting sort of the class's particles by cell (CSR form).
struct cell_level {
  real max_radius = 0;                 ///< largest radius in the class [m]
  real cell_size = 0;                  ///< edge of a cubic cell [m]
  std::array<std::int64_t, 3> dims{};  ///< cells per axis
  std::vector<index_t> cell_start;     ///< size cells+1: particles of cell c are items[start[c]..start[c+1])
  std::vector<index_t> items;          ///< particle indices ordered by cell

  [[nodiscard]] std::int64_t cell_count() const { return dims[0] * dims[1] * dims[2]; }
};

/// Linked-cell grid in levels. Level k holds the particles with radius in
/// (r_min 2^(k-1), r_min 2^k] (level 0: up to r_min); its cells measure 2 r_max(k) + skin, so a
/// particle of level k finds every neighbour of its own or a smaller class by scanning a
/// neighbourhood whose size in cells is set by the ratio of radii, not by the largest particle.
class cell_grid {
public:
  /// Bins the particles. `skin` [m] is added to every contact distance.
  void build(const storage::particle_store& s, real skin) {
    const std::size_t n = s.size();
    m_level_of.resize(n);
    m_levels_used = 0;
    if (n == 0) return;
    real rmin = std::numeric_limits<real>::max();
    m_lo = vec3::Constant(std::numeric_limits<real>::max());
    m_hi = vec3::Constant(std::numeric_limits<real>::lowest());
    for (std::size_t i = 0; i < n; ++i) {
      rmin = std::min(rmin, s.radius[i]);
      const vec3 x = s.position(i);
      m_lo = m_lo.cwiseMin(x);
      m_hi = m_hi.cwiseMax(x);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const real ratio = s.radius[i] / rmin;
      // Clamped as a real first: a ratio of infinity (or NaN) must not reach the cast.
      const real level = ratio <= 1 ? 0 : std::ceil(std::log2(ratio) - 1e-12);
      const int k = level < max_levels - 1 ? static_cast<int>(level) : max_levels - 1;
      m_level_of[i] = static_cast<std::uint8_t>(k);
      m_levels_used = std::max(m_levels_used, k + 1);
    }
    const vec3 extent = (m_hi - m_lo).cwiseMax(vec3::Constant(1e-12));
    for (int k = 0; k < m_levels_used; ++k) m_levels[k].max_radius = 0;
    for (std::size_t i = 0; i < n; ++i) {
      cell_level& l = m_levels[m_level_of[i]];
      l.max_radius = std::max(l.max_radius, s.radius[i]);
    }
    for (int k = 0; k < m_levels_used; ++k) {
      cell_level& l = m_levels[k];
      real h = 2 * l.max_radius + skin;
      if (l.max_radius == 0) h = extent.maxCoeff() + skin;  // empty level: one cell
      // A particle that flew far away must not make the grid huge: at most ~8 cells per particle.
      const real min_h = std::cbrt(extent.prod() / (8.0 * static_cast<real>(n) + 1));
      h = std::max(h, min_h);
      // ... nor one far away along a line of flat particles: cells counted in reals, so that
      // the count cannot overflow, and the cells grown until there are at most 8 n + 1024.
      auto cells_along = [&](int a) {  // (an extent beyond the largest real: one cell)
        const real c = std::floor(extent[a] / h) + 1;
        return c >= 1 ? c : real(1);
      };
      while (cells_along(0) * cells_along(1) * cells_along(2) > 8.0 * static_cast<real>(n) + 1024) h *= 2;
      l.cell_size = h;
      for (int a = 0; a < 3; ++a) l.dims[a] = static_cast<std::int64_t>(cells_along(a));
      l.cell_start.assign(static_cast<std::size_t>(l.cell_count()) + 1, 0);
    }
    m_cell_of.resize(n);
    m_coarse_layer_of.resize(n);
    const cell_level& coarse = m_levels[m_levels_used - 1];
    for (std::size_t i = 0; i < n; ++i) {
      const cell_level& l = m_levels[m_level_of[i]];
      m_cell_of[i] = static_cast<index_t>(linear_cell(l, s.position(i)));
      m_coarse_layer_of[i] = static_cast<index_t>(
          clamped_cell((s.position.z[i] - m_lo[2]) / coarse.cell_size, 0, coarse.dims[2] - 1));
    }
    for (std::size_t i = 0; i < n; ++i) ++m_levels[m_level_of[i]].cell_start[m_cell_of[i] + 1];
    for (int k = 0; k < m_levels_used; ++k) {
      cell_level& l = m_levels[k];
      for (std::size_t c = 1; c < l.cell_start.size(); ++c) l.cell_start[c] += l.cell_start[c - 1];
      l.items.resize(l.cell_start.back());
      m_fill.assign(l.cell_start.begin(), l.cell_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        if (m_level_of[i] == k) l.items[m_fill[m_cell_of[i]]++] = static_cast<index_t>(i);
    }
  }

  /// Calls f(j) for every particle j of level <= level(i) whose centre may lie within
  /// r_i + r_j + skin of particle i: those with j's level below i's, and those of i's own level
  /// with j < i, so that every pair is visited once over all i (half list). Looking back, not
  /// ahead: the contact kernel walks the rows in order, so a j < i (same level) had its packed
  /// particle and load line touched by its own row a moment before, and they are still in L2
  /// (+7 % particle-steps/s at 20,000 beads, bench/README.md).
  template <class F>
  void for_each_candidate(const storage::particle_store& s, index_t i, real skin, F&& f) const {
    const int li = m_level_of[i];
    const vec3 x = s.position(i);
    for (int k = 0; k <= li; ++k) {
      const cell_level& l = m_levels[k];
      if (l.items.empty()) continue;
      const real reach = s.radius[i] + l.max_radius + skin;
      std::array<std::int64_t, 3> c0{}, c1{};
      for (int a = 0; a < 3; ++a) {
        c0[a] = clamped_cell((x[a] - reach - m_lo[a]) / l.cell_size, 0, l.dims[a] - 1);
        c1[a] = clamped_cell((x[a] + reach - m_lo[a]) / l.cell_size, -1, l.dims[a] - 1);
      }
      for (std::int64_t cz = c0[2]; cz <= c1[2]; ++cz)
        for (std::int64_t cy = c0[1]; cy <= c1[1]; ++cy) {
          const std::int64_t row = (cz * l.dims[1] + cy) * l.dims[0];
          const index_t b = l.cell_start[static_cast<std::size_t>(row + c0[0])];
          const index_t e = l.cell_start[static_cast<std::size_t>(row + c1[0] + 1)];
          for (index_t p = b; p < e; ++p) {
            const index_t j = l.items[p];
            if (k == li && j >= i) continue;
            f(j);
          }
        }
    }
  }

  [[nodiscard]] int levels() const noexcept { return m_levels_used; }
  [[nodiscard]] const cell_level& level(int k) const { return m_levels[k]; }
  [[nodiscard]] int level_of(index_t i) const { return m_level_of[i]; }
  /// Linear cell index of particle i in its own level (x fastest), for spatial re-sorting.
  [[nodiscard]] index_t cell_of(index_t i) const { return m_cell_of[i]; }
  /// The layer (z index, 0 .. level(levels() - 1).dims[2] - 1) of the coarsest level's cells
  /// that holds particle i: the re-sort orders by it first, so that small and large particles
  /// side by side in space sit close in memory too.
  [[nodiscard]] index_t coarse_layer_of(index_t i) const { return m_coarse_layer_of[i]; }

  static constexpr int max_levels = 8;

private:
  /// floor(v) clamped to [lo, hi], clamped as a real before the cast: v may be huge, infinite or
  /// NaN (a particle far away, a corrupt checkpoint), which no cast to an integer may see.
  [[nodiscard]] static std::int64_t clamped_cell(real v, std::int64_t lo, std::int64_t hi) {
    const real f = std::floor(v);
    if (!(f > static_cast<real>(lo))) return lo;
    if (f >= static_cast<real>(hi)) return hi;
    return static_cast<std::int64_t>(f);
  }

  [[nodiscard]] std::int64_t linear_cell(const cell_level& l, const vec3& x) const {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = clamped_cell((x[a] - m_lo[a]) / l.cell_size, 0, l.dims[a] - 1);
    return (c[2] * l.dims[1] + c[1]) * l.dims[0] + c[0];
  }

  std::array<cell_level, max_levels> m_levels{};
  int m_levels_used = 0;
  vec3 m_lo = vec3::Zero(), m_hi = vec3::Zero();
  std::vector<std::uint8_t> m_level_of;
  std::vector<index_t> m_cell_of, m_coarse_layer_of;
  std::vector<index_t> m_fill;
};

}  // namespace granulartriax::neighbour
