// SPDX-License-Identifier: MIT
// force_buffers: the per-thread buffers of a simulation's force pass (load rings, packing rings,
// side buffers, force columns, statistics), sized once and grown only between steps.
#pragma once

#include <granulartriax/contact/pair_forces.hpp>
#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/integrate/concepts.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/simulation/fault_check.hpp>
#include <granulartriax/simulation/step_profile.hpp>
#include <granulartriax/storage/aligned_vector.hpp>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <vector>

namespace granulartriax::simulation {

/// Where the force pass puts the forces [N], torques [N m] and rolling-torque magnitudes [N m] of
/// particles [first, ...): particle i's at element i - first. The store's own arrays (first = 0),
/// or a thread's columns (force_buffers::finish_columns) when nobody reads them in the store.
struct force_columns {
  real *fx, *fy, *fz, *tx, *ty, *tz, *rolling;
  std::size_t first;
  [[nodiscard]] integrate::load_columns from(std::size_t begin) const {
    const std::size_t k = begin - first;
    return {fx + k, fy + k, fz + k, tx + k, ty + k, tz + k, rolling + k};
  }
};

/// Wall times of a force pass [s]: the force hooks, and thread 0's second half kick and fault
/// scan; whether every particle got the next step's half kick and drift, or a fault scan found
/// something and some did not.
struct force_times {
  double hooks = 0, kick = 0, scan = 0;
  bool drifted = false;
  bool drift_skipped = false;
};

/// Each thread's buffers of the force pass. A given thread count gives the same bits whatever
/// the buffers' sizes: they only hold what a thread adds before it is added to the store.
struct force_buffers {
  // Per thread: what it adds to particles another thread also adds to (one line per particle;
  // with one thread, nothing).
  std::vector<storage::aligned_vector<contact::kernel_load>> side;
  // Each thread's ring of particles packed for the vector kernels (contact::packing_window, in
  // builds with contact::packed_kernels), ring_slots slots each.
  std::vector<storage::aligned_vector<real>> rings;
  std::size_t ring_slots = 0;
  // Each thread's load ring (contact::load_ring), load_slots lines each.
  std::vector<storage::aligned_vector<contact::kernel_load>> load_rings;
  std::size_t load_slots = 0;
  // Each thread's forces, torques and rolling torques of a piece it finishes inside run()
  // (force_columns), 7 columns of load_slots reals.
  std::vector<storage::aligned_vector<real>> finish_columns;
  std::vector<contact::kernel_stats> pair_stats, wall_stats;
  std::vector<fault_scan> scans;  // each block, last step
  // Each thread's times in the contacts phase, on a cache line of its own (summed every step).
  struct alignas(64) padded_thread_time {
    step_profile::thread_time time;
  };
  std::vector<padded_thread_time> times;

  /// Every buffer for `threads` threads and a store of `particles`; the rings start empty.
  void allocate(int threads, std::size_t particles) {
    const auto t = static_cast<std::size_t>(threads);
    side.assign(t, storage::aligned_vector<contact::kernel_load>(threads > 1 ? particles : 0));
    rings.assign(t, {});
    ring_slots = 0;
    load_rings.assign(t, {});
    finish_columns.assign(t, {});
    load_slots = 0;
    pair_stats.assign(t, {});
    wall_stats.assign(t, {});
    scans.assign(t, {});
    times.assign(t, {});
  }

  /// Each packing ring at least as large as the list's window span, in slots a power of 2:
  /// grown after a rebuild that needs more, never shrunk.
  template <neighbour::NeighbourList List>
  void size_rings(const List& list) {
    const std::size_t slots = std::bit_ceil(std::max<std::size_t>(list.window_span(), 64));
    if (slots <= ring_slots) return;
    ring_slots = slots;
    // x, y, z, r (4 reals) then r, v, 1/m, omega (8 reals) per slot: the second part starts on
    // a 64-byte line, as 4 x (at least 64) reals are a multiple of 8.
    for (auto& ring : rings) ring.assign(12 * slots, real(0));
  }

  /// Each load ring large enough for the pair kernel's windows (contact::pair_forces():
  /// window_span() for a law in lane form, two chunks' windows for another, `lane_law`), plus the
  /// lane_width particles a finish may hold back; in lines a power of 2, grown after a rebuild
  /// that needs more, never shrunk. A ring that grows starts cleared: it grows only between
  /// steps, when every line has been finished.
  template <neighbour::NeighbourList List>
  void size_load_rings(const List& list, bool lane_law) {
    std::size_t span = list.window_span();
    if (!lane_law) {
      const auto& lo = list.window_lo;
      const auto& hi = list.window_hi;
      for (std::size_t c = 0; c < lo.size(); ++c)
        span = std::max<std::size_t>(span, hi[std::min(c + 1, hi.size() - 1)] - lo[c]);
    }
    const std::size_t slots = std::bit_ceil(std::max<std::size_t>(span + lane_width, 64));
    if (slots <= load_slots) return;
    load_slots = slots;
    for (auto& ring : load_rings) ring.assign(slots, contact::kernel_load{});
    for (auto& c : finish_columns) c.assign(7 * slots, real(0));
  }

  /// Thread t's columns, for pieces that start at particle `first` (at most load_slots long).
  [[nodiscard]] force_columns thread_columns(std::size_t t, std::size_t first) {
    real* const columns = finish_columns[t].data();
    const std::size_t c = load_slots;
    return {columns,         columns + c,     columns + 2 * c, columns + 3 * c,
            columns + 4 * c, columns + 5 * c, columns + 6 * c, first};
  }
};

}  // namespace granulartriax::simulation
