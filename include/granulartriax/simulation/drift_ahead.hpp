// SPDX-License-Identifier: MIT
// drift_ahead: what a simulation keeps to give each particle the next step's half kick and drift
// inside the present step's force pass, and to tell without a pass over the store whether any
// particle then moved skin/2 since the neighbour list was built.
#pragma once

#include <granulartriax/core/threads.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/simulation/fault_check.hpp>
#include <granulartriax/simulation/thread_plan.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <utility>

namespace granulartriax::simulation {

/// Below this many particles the half kick and the drift that open a step run on one thread: a
/// parallel region costs more. On this 2-core machine kick, drift, kick on 2 threads took 15 ns
/// per particle against 12.5 on one at 2,000 particles, and 8.8 against 10.3 at 5,000
/// (bench/README.md, "What paid"). The second half kick and the fault scans share the contacts'
/// parallel region, so they use every thread at any size.
inline constexpr std::size_t parallel_drift_threshold = 4096;

/// Whether a step drifts ahead, and how it then tells that a particle moved skin/2: `exact` from
/// the list's build positions, as the drift pass does; `bound` from a bound on every particle's
/// move since the build, which grows by dt max |v| a step, and needs no build positions while it
/// stays below move_bound_limit(); `exact_only` as `exact` without keeping the bound (force hooks,
/// which may move particles, ran). Each gives the same answer: the bound only ever proves that
/// none moved.
enum class ahead_mode { none, exact_only, exact, bound };

/// The drift-ahead state between two steps.
struct drift_ahead {
  /// The last step did the next one's half kick and drift; `beyond` of the particles then stood
  /// skin/2 or more from where the list was built.
  bool drifted = false;
  std::size_t beyond = 0;
  /// A bound on how far any particle moved since the list was built [m], valid when nothing but
  /// the drift moved them since it was computed, and the last drift's contribution to it [m].
  bool bound_valid = false;
  real bound = 0, step = 0;

  /// How far below skin/2 the bound must stay to prove that no particle moved skin/2 [m]: 1 %
  /// below, far more than the rounding of the squared distances the build positions would give
  /// (a few units in the last place).
  [[nodiscard]] static real move_bound_limit(real skin) { return 0.99 * 0.5 * skin; }

  /// What a drift's rounding may add to a particle's move, beyond dt |v| [m]: a few units in the
  /// last place of its coordinates (at most the largest at the build plus skin/2), with room.
  template <neighbour::NeighbourList List>
  [[nodiscard]] static real position_rounding(const List& list, real skin) {
    return 1e-14 * (list.largest_coordinate() + skin);
  }

  /// The mode of a force pass that `ahead` (or not) drifts ahead, after force hooks or not.
  [[nodiscard]] ahead_mode mode(bool ahead, bool hooks, real skin) const {
    return !ahead                                                     ? ahead_mode::none
           : hooks                                                    ? ahead_mode::exact_only
           : bound_valid && bound + 2 * step < move_bound_limit(skin) ? ahead_mode::bound
                                                                      : ahead_mode::exact;
  }

  /// After a force pass in mode `mode` (not none) with the blocks' `scans`: the count of particles
  /// that moved skin/2 and the new bound, from the bound where it still proves it, else from the
  /// build positions (exact_moves()). Whether every particle drifted (no scan found a fault).
  template <neighbour::NeighbourList List>
  bool after_pass(ahead_mode mode, std::span<const fault_scan> scans, real dt, real skin, bool hooks,
                  const thread_plan& plan, const List& list, const storage::particle_store& s) {
    std::size_t moved = 0;
    real speed2 = 0, move2 = 0;
    bool skipped = false;
    for (const fault_scan& f : scans) {
      moved += f.drifted_beyond;
      speed2 = std::max(speed2, f.largest_speed2);
      move2 = std::max(move2, f.largest_move2);
      skipped = skipped || f.drift_skipped;
    }
    // The drift moved no particle by more than dt |v| and the rounding of its position.
    step = dt * std::sqrt(speed2) * (1 + 1e-12) + position_rounding(list, skin);
    bool from_bound = mode == ahead_mode::bound;
    if (from_bound && bound + step >= move_bound_limit(skin)) {
      // The bound no longer proves it: the build positions decide, and give a new bound.
      const auto moves = exact_moves(plan, list, s);
      moved = moves.first;
      move2 = moves.second;
      from_bound = false;
    }
    bound = from_bound ? bound + step : std::sqrt(move2) * (1 + 1e-12) + position_rounding(list, skin);
    beyond = moved;
    bound_valid = !hooks;  // a hook may move particles before the next drift
    return !skipped;
  }

  /// Over the whole store, from the build positions: how many particles moved more than skin/2,
  /// and the largest squared move [m^2]; by the plan's blocks, as the drift pass splits the store.
  template <neighbour::NeighbourList List>
  [[nodiscard]] static std::pair<std::size_t, real> exact_moves(const thread_plan& plan, const List& list,
                                                                const storage::particle_store& s) {
    const std::size_t n = s.size();
    const int threads = plan.threads();
    std::size_t beyond = 0;
    real move2 = 0;
#pragma omp parallel num_threads(threads) reduction(+ : beyond) reduction(max : move2) if (threads > 1 && n >= parallel_drift_threshold)
    {
      const team_place place = this_team_place();
      for (int block = place.thread; block < threads; block += place.size) {
        const std::size_t lo = plan.block_begin(block), hi = plan.block_begin(block + 1);
        beyond += list.moved_beyond_half_skin(s, lo, hi);
        move2 = std::max(move2, list.largest_move2(s, lo, hi));
      }
    }
    return {beyond, move2};
  }
};

}  // namespace granulartriax::simulation
