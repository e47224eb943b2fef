// SPDX-License-Identifier: MIT
// thread_plan: how a step's work is split over threads (static blocks of the store) and which
// particles each thread's kernels write to.
#pragma once

#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/concepts.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granulartriax::simulation {

/// Thread t owns the block [block_begin(t), block_begin(t + 1)) of the store: the same split for
/// the same thread count and store size, so that a thread count gives the same bits every run.
class thread_plan {
public:
  /// The thread count for a store of `particles`: `asked` when positive, else the OpenMP default,
  /// or 1 below 2,000 particles (a parallel region costs more there); 1 without OpenMP.
  void plan(int asked, std::size_t particles) {
#ifdef _OPENMP
    m_threads = asked > 0 ? asked : (particles < 2000 ? 1 : omp_get_max_threads());
#else
    (void)asked;
    m_threads = 1;
#endif
    m_particles = particles;
    m_touched.assign(static_cast<std::size_t>(m_threads), {});
    m_exclusive.assign(static_cast<std::size_t>(m_threads), {});
  }

  [[nodiscard]] int threads() const noexcept { return m_threads; }

  /// The first particle of thread t's block.
  [[nodiscard]] std::size_t block_begin(int t) const {
    return m_particles * static_cast<std::size_t>(t) / static_cast<std::size_t>(m_threads);
  }

  /// [lo, hi) of the particles block t's kernels write to: its rows and their neighbours.
  [[nodiscard]] const std::pair<std::size_t, std::size_t>& touched(std::size_t t) const {
    return m_touched[t];
  }
  /// [lo, hi) of the particles of block t that no other thread writes to.
  [[nodiscard]] const std::pair<std::size_t, std::size_t>& exclusive(std::size_t t) const {
    return m_exclusive[t];
  }

  /// The touched and exclusive ranges from the neighbour list as built now, for a store of
  /// `particles`. With a half list in cell order, a block's kernels write to the block and a
  /// little beyond, so the other threads need only add that part of its side buffer.
  template <neighbour::NeighbourList List>
  void update(const List& list, std::size_t particles) {
    m_particles = particles;
    for (int t = 0; t < m_threads; ++t) {
      std::size_t lo = block_begin(t), hi = block_begin(t + 1);
      for (std::size_t i = block_begin(t); i < block_begin(t + 1); ++i) {
        const index_t b = list.offsets[i], e = list.offsets[i + 1];
        if (b == e) continue;
        // Rows are sorted: the first and last entries are the smallest and largest j.
        lo = std::min<std::size_t>(lo, list.neighbours[b]);
        hi = std::max<std::size_t>(hi, list.neighbours[e - 1] + std::size_t(1));
      }
      m_touched[static_cast<std::size_t>(t)] = {lo, hi};
    }
    // Each block's particles no other thread writes to: the block less the other threads'
    // touched ranges, which reach into it from below or from above. Its bounds are whole
    // groups of lane_width from the block's start (or its end): the kick runs on the groups
    // it ran on when the whole block was kicked after the kernels, so the bits stay the same.
    for (int t = 0; t < m_threads; ++t) {
      const std::size_t lo = block_begin(t), hi = block_begin(t + 1);
      std::size_t ex_lo = lo, ex_hi = hi;
      for (int k = 0; k < m_threads; ++k) {
        const auto [tlo, thi] = m_touched[static_cast<std::size_t>(k)];
        if (k < t) ex_lo = std::max(ex_lo, std::min(hi, thi));
        if (k > t) ex_hi = std::min(ex_hi, std::max(lo, tlo));
      }
      ex_lo = std::min(hi, lo + (ex_lo - lo + lane_width - 1) / lane_width * lane_width);
      if (ex_hi < hi) ex_hi = lo + (ex_hi - lo) / lane_width * lane_width;
      m_exclusive[static_cast<std::size_t>(t)] = {ex_lo, std::max(ex_lo, ex_hi)};
    }
  }

private:
  int m_threads = 1;
  std::size_t m_particles = 0;
  std::vector<std::pair<std::size_t, std::size_t>> m_touched;
  std::vector<std::pair<std::size_t, std::size_t>> m_exclusive;
};

}  // namespace granulartriax::simulation
