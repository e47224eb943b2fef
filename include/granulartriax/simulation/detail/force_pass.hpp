// SPDX-License-Identifier: MIT
// simulation<Policies>'s force pass: the drift pass that opens a step, and compute_forces(), which
// adds gravity, the hooks' forces and the contacts and finishes each particle (second half kick,
// fault scan, drift ahead) while its lines are in cache. Included by simulation.hpp.
#pragma once

#include <granulartriax/simulation/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace granulartriax::simulation {

namespace detail {

/// The particles of a block per chunk of the integrator's passes: the drift finds the velocities
/// the kick wrote, and the rebuild check the positions the drift wrote, in L1.
inline constexpr std::size_t integrate_chunk = 1024;

/// The particles of a wall list `near` in slots [lo, hi).
[[nodiscard]] inline std::span<const index_t> rows_of(const std::vector<index_t>& near, std::size_t lo,
                                                      std::size_t hi) {
  const auto first = std::lower_bound(near.begin(), near.end(), static_cast<index_t>(lo));
  const auto last = std::lower_bound(first, near.end(), static_cast<index_t>(hi));
  return {near.data() + (first - near.begin()), static_cast<std::size_t>(last - first)};
}

}  // namespace detail

/// The half kick by dt/2 and the drift by dt of every particle, each thread on its block of the
/// store, chunk by chunk; whether some particle moved more than skin/2 since the neighbour list
/// was built. The first pass of a step: its own parallel region, on one thread below
/// parallel_drift_threshold particles.
template <class Policies>
bool simulation<Policies>::drift_blocks(real dt) {
  const std::size_t n = m_store.size();
  if (!m_list.built_for(m_store)) {
    m_integrator.kick(m_store, 0.5 * dt, 0, n);
    m_integrator.drift(m_store, dt, 0, n);
    return true;
  }
  const int threads = m_plan.threads();
  std::size_t beyond = 0;
#pragma omp parallel num_threads(threads) reduction(+ : beyond) if (threads > 1 && n >= parallel_drift_threshold)
  {
    const team_place place = this_team_place();
    const int t = place.thread, team = place.size;
    // By the blocks of the forces pass, even on fewer threads: the kick's lanes then start where
    // they start when that pass kicks a block, or drifts it ahead inside run() (with fused
    // multiply-adds, a particle's bits depend on whether it is in a lane group or the rest).
    for (int block = t; block < threads; block += team) {
      const std::size_t lo = m_plan.block_begin(block), hi = m_plan.block_begin(block + 1);
      for (std::size_t b = lo; b < hi; b += detail::integrate_chunk) {
        const std::size_t e = std::min(hi, b + detail::integrate_chunk);
        m_integrator.kick(m_store, 0.5 * dt, b, e);
        m_integrator.drift(m_store, dt, b, e);
        beyond += m_list.moved_beyond_half_skin(m_store, b, e);
      }
    }
  }
  return beyond > 0;
}

/// Gravity, the force hooks, then the contacts. The contact kernels read the store in place
/// (contact::store_particles) and each thread adds into a ring of load lines of its own
/// (contact::load_ring). As the pair kernel passes particles of its block, it hands them back
/// (`on_final`): the thread adds their wall contacts, sets their force (gravity, or what the
/// hooks left, plus the load) and, with `finish_step`, gives them the step's second half kick
/// and scans them for faults (force_buffers::scans, for check_faults()), while their lines
/// are in L2. Particles another thread also adds to go to the thread's side buffer instead
/// (force_buffers::side); after a barrier each thread adds every buffer's share of those of its block in
/// thread order, then kicks and scans them. A given thread count gives bitwise the same result,
/// and the same as adding whole load buffers after the kernels.
/// With `drift_ahead` (and `finish_step`), each particle then also gets the next step's half
/// kick and drift (advance()).
template <class Policies>
force_times simulation<Policies>::compute_forces(bool finish_step, bool drift_ahead) {
  using clock = std::chrono::steady_clock;
  const std::size_t n = m_store.size();
  const int threads = m_plan.threads();
  const real dt = m_params.time_step;
  // Hooks are user code: they run alone, after gravity and before the contacts.
  const bool hooks = !m_force_hooks.empty();
  force_times times;
  if (hooks) {
    apply_gravity(0, n);
    auto t = clock::now();
    for (std::size_t k = 0; k < m_force_hooks.size(); ++k) {
      m_force_hooks[k](*this);
      const auto t_next = clock::now();
      const double dt_hook = seconds_between(t, t_next);
      m_profile.hooks[k].seconds += dt_hook;
      times.hooks += dt_hook;
      t = t_next;
    }
  }

  const std::size_t np = m_walls.planes(), nc = m_walls.cylinders();
  m_walls.clear_thread_loads();
  const bool bounds = bounds_active(m_params);
  // Inside run(), with an integrator that kicks from columns, the particles the kernels finish
  // keep their forces out of the store: the next step overwrites them before anyone reads them.
  // (Not with hooks: they wrote the store's forces already, and the columns would only copy them.)
  const bool columns_ahead =
      finish_step && drift_ahead && !hooks && integrate::ColumnKickIntegrator<integrator>;
  // How the drift ahead tells whether a particle moved skin/2: from the bound on every
  // particle's move (move_bound_limit()) when it holds, else from the build positions.
  // With hooks, which may move particles, only the build positions (and no bound is kept).
  const ahead_mode ahead = m_ahead.mode(finish_step && drift_ahead, hooks, m_skin);
  for (auto& slot : m_buffers.times) slot.time = {};
  if constexpr (contact::packed_kernels) m_buffers.size_rings(m_list);
  m_buffers.size_load_rings(m_list, contact::LaneContactLaw<contact_law>);
  const std::size_t load_slots = m_buffers.load_slots;
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const team_place place = this_team_place();
    const int t = place.thread, team = place.size;
    // Static blocks of rows: the same split for the same thread count. A team smaller than
    // asked (step() called inside the caller's own parallel region, a thread limit) still
    // does every block: thread t takes blocks t, t + team, ..., each into its own buffers, so
    // the result is the same bits as with a thread per block.
    const auto t_start = clock::now();
    // With the vector kernels, each thread's pair kernel packs the particles it reads into the
    // thread's own ring as it walks the list (after the hooks, which may move particles).
    contact::store_particles p(m_store);
    if constexpr (contact::packed_kernels) {
      real* ring = m_buffers.rings[static_cast<std::size_t>(t)].data();
      p.window = {ring, ring + 4 * m_buffers.ring_slots, m_buffers.ring_slots};
    }
    const contact::load_ring ring{m_buffers.load_rings[static_cast<std::size_t>(t)].data(), load_slots - 1};
    double kick_seconds = 0, scan_seconds = 0;
    for (int block = t; block < threads; block += team) {
      const auto k = static_cast<std::size_t>(block);
      const std::size_t lo = m_plan.block_begin(block), hi = m_plan.block_begin(block + 1);
      // (Plain names, not structured bindings: clang 14 does not capture those in lambdas.)
      const std::size_t touched_lo = m_plan.touched(k).first, touched_hi = m_plan.touched(k).second;
      const std::size_t ex_lo = m_plan.exclusive(k).first, ex_hi = m_plan.exclusive(k).second;
      if constexpr (contact::packed_kernels) {
        p.window.first = touched_lo;
        p.window.last = touched_hi;
      }
      contact::kernel_load* side = m_buffers.side[k].data();
      contact::kernel_stats pair_stats, wall_stats;
      fault_scan scan;
      // Particles [touched_lo, finished) are done with: handed back by the pair kernel, their
      // walls added, finished or moved to the side buffer, their lines cleared.
      std::size_t finished = touched_lo;
      // The particles [a, b) (b - a at most the ring's lines, so that none shares a line with
      // a particle still open): their walls, then their forces.
      const auto finish_piece = [&](std::size_t a, std::size_t b) {
        // The walls after the pairs, wall after wall, as the loads were always summed.
        const std::size_t wa = std::max(a, lo), wb = std::min(b, hi);
        if (wa < wb) {
          for (std::size_t w = 0; w < np; ++w)
            contact::plane_forces(p, m_walls.plane_unchecked(w), m_materials, m_law, dt,
                                  m_walls.plane_history(w), detail::rows_of(m_walls.plane_list(w), wa, wb),
                                  ring, m_walls.thread_plane_load(k, w), wall_stats);
          for (std::size_t w = 0; w < nc; ++w)
            contact::cylinder_forces(p, m_walls.cylinder_unchecked(w), m_materials, m_law, dt,
                                     m_walls.cylinder_history(w),
                                     detail::rows_of(m_walls.cylinder_list(w), wa, wb), ring,
                                     m_walls.thread_cylinder_load(k, w), wall_stats);
        }
        const auto to_side = [&](std::size_t from, std::size_t to) {
          for (std::size_t q = from; q < to; ++q) {
            side[q] = ring[q];
            ring[q] = {};
          }
        };
        const std::size_t ea = std::max(a, ex_lo), eb = std::min(b, ex_hi);
        if (ea >= eb) {
          to_side(a, b);
          return;
        }
        to_side(a, ea);
        to_side(eb, b);
        // Inside run() (drift_ahead), forces nobody reads in the store stay in the thread's
        // columns: the kicks read them from there.
        if (columns_ahead) {
          const force_columns out = m_buffers.thread_columns(static_cast<std::size_t>(t), ea);
          finish_particles(ring, ea, eb, hooks, out);
          kick_and_scan(ea, eb, bounds, ahead, scan, kick_seconds, scan_seconds, &out);
        } else {
          finish_particles(ring, ea, eb, hooks, store_columns());
          if (finish_step) kick_and_scan(ea, eb, bounds, ahead, scan, kick_seconds, scan_seconds);
        }
      };
      // Short of the end, bounds are whole groups of lane_width from the block's start
      // (update_touched()).
      const auto aligned = [&](std::size_t q) {
        return q >= touched_hi || q <= lo ? q : lo + (q - lo) / lane_width * lane_width;
      };
      const auto finish_below = [&](std::size_t bound) {
        bound = aligned(std::min(bound, touched_hi));
        while (finished < bound) {
          const std::size_t b = std::max(finished + 1, aligned(std::min(bound, finished + load_slots)));
          finish_piece(finished, b);
          finished = b;
        }
      };
      GRANULARTRIAX_ASSERT(m_pair_history.size() == m_list.neighbours.size() * history_size,
                           "the pair history is laid out for the list's rows (pair_history::follow())");
      contact::pair_forces(p, m_list, m_pair_history.data(), m_materials, m_law, dt, lo, hi, ring, pair_stats,
                           finish_below);
      finish_below(touched_hi);
      m_buffers.pair_stats[k] = pair_stats;
      m_buffers.wall_stats[k] = wall_stats;
      m_buffers.scans[k] = scan;
    }
    const auto t_kernels = clock::now();
    if (team > 1) {
#pragma omp barrier
    }
    const auto t_barrier = clock::now();
    // The particles of each block that other threads also add to, [lo, ex_lo) and [ex_hi, hi):
    // every buffer's share, in buffer order, added to gravity's (set here when no hook ran),
    // then with finish_step the second half kick and the fault scan, chunk by chunk, so that
    // the kick finds the forces, and the scan the velocities, it reads in L1.
    for (int block = t; block < threads; block += team) {
      const auto k = static_cast<std::size_t>(block);
      const std::size_t lo = m_plan.block_begin(block), hi = m_plan.block_begin(block + 1);
      const auto [ex_lo, ex_hi] = m_plan.exclusive(k);
      fault_scan scan = m_buffers.scans[k];
      for (const auto& [from, to] : {std::pair{lo, ex_lo}, std::pair{ex_hi, hi}})
        for (std::size_t b = from; b < to; b += detail::integrate_chunk) {
          const std::size_t e = std::min(to, b + detail::integrate_chunk);
          if (!hooks) apply_gravity(b, e);
          for (int j = 0; j < threads; ++j) add_loads(j, b, e);
          if (finish_step) kick_and_scan(b, e, bounds, ahead, scan, kick_seconds, scan_seconds);
        }
      m_buffers.scans[k] = scan;
    }
    step_profile::thread_time& own = m_buffers.times[static_cast<std::size_t>(t)].time;
    own.kernels = seconds_between(t_start, t_kernels);
    own.waiting = seconds_between(t_kernels, t_barrier);
    own.finishing = seconds_between(t_barrier, clock::now());
    if (t == 0) {
      times.kick = kick_seconds;
      times.scan = scan_seconds;
    }
  }
  // A step's contacts phase only (not the forces of prepare()), as step() counts `contacts`.
  for (int t = 0; finish_step && t < threads; ++t) {
    const step_profile::thread_time& own = m_buffers.times[static_cast<std::size_t>(t)].time;
    step_profile::thread_time& sum = m_profile.threads[static_cast<std::size_t>(t)];
    sum.kernels += own.kernels;
    sum.waiting += own.waiting;
    sum.finishing += own.finishing;
  }
  if (ahead != ahead_mode::none) {
    times.drifted = m_ahead.after_pass(ahead, m_buffers.scans, dt, m_skin, hooks, m_plan, m_list, m_store);
    times.drift_skipped = !times.drifted;
  }
  m_pair_stats = {};
  m_wall_stats = {};
  for (int t = 0; t < threads; ++t) {
    m_pair_stats.merge(m_buffers.pair_stats[static_cast<std::size_t>(t)]);
    m_wall_stats.merge(m_buffers.wall_stats[static_cast<std::size_t>(t)]);
  }
  m_walls.sum_thread_loads(threads);
  return times;
}

template <class Policies>
force_columns simulation<Policies>::store_columns() {
  return {m_store.force.x.data(),        m_store.force.y.data(),
          m_store.force.z.data(),        m_store.torque.x.data(),
          m_store.torque.y.data(),       m_store.torque.z.data(),
          m_store.rolling_torque.data(), 0};
}

/// Gravity on the particles [begin, end) that are not fixed, into `out` (the store's arrays
/// by default); torques and rolling torques are cleared.
template <class Policies>
void simulation<Policies>::apply_gravity(std::size_t begin, std::size_t end, const force_columns& out) {
  const vec3 g = m_params.gravity;
  const std::size_t o = out.first;
  for (std::size_t i = begin; i < end; ++i) {
    const real m = (m_store.groups[i] & storage::group_fixed) ? real(0) : 1 / m_store.inv_mass[i];
    out.fx[i - o] = m * g.x();
    out.fy[i - o] = m * g.y();
    out.fz[i - o] = m * g.z();
    out.tx[i - o] = 0;
    out.ty[i - o] = 0;
    out.tz[i - o] = 0;
    out.rolling[i - o] = 0;
  }
}

/// Adds side buffer b's share of particles [lo, hi) to the store and clears it.
template <class Policies>
void simulation<Policies>::add_loads(int b, std::size_t lo, std::size_t hi) {
  contact::kernel_load* l = m_buffers.side[static_cast<std::size_t>(b)].data();
  const auto [touched_lo, touched_hi] = m_plan.touched(static_cast<std::size_t>(b));
  for (std::size_t i = std::max(lo, touched_lo); i < std::min(hi, touched_hi); ++i) {
    m_store.force.add(i, l[i].force);
    m_store.torque.add(i, l[i].torque);
    m_store.rolling_torque[i] += l[i].rolling;
    l[i] = {};
  }
}

/// The forces of particles [begin, end), which only this thread's kernels added to: their
/// lines of `ring` added to what the hooks left in the store (`hooks`) or to gravity, and
/// cleared, into `out`. On one thread without hooks, m g + the load in one expression, as the
/// one pass over the store that did it before; else gravity (or the hooks'
/// forces), then the load, in two loops, as the two passes did: each rounds as it did.
template <class Policies>
void simulation<Policies>::finish_particles(const contact::load_ring& ring, std::size_t begin,
                                            std::size_t end, bool hooks, const force_columns& out) {
  const std::size_t o = out.first;
  const bool in_store = out.fx == m_store.force.x.data();
  if (!hooks && m_plan.threads() == 1) {
    const vec3 g = m_params.gravity;
    for (std::size_t i = begin; i < end; ++i) {
      contact::kernel_load& l = ring[i];
      const real m = (m_store.groups[i] & storage::group_fixed) ? real(0) : 1 / m_store.inv_mass[i];
      out.fx[i - o] = m * g.x() + l.force.x();
      out.fy[i - o] = m * g.y() + l.force.y();
      out.fz[i - o] = m * g.z() + l.force.z();
      out.tx[i - o] = 0 + l.torque.x();
      out.ty[i - o] = 0 + l.torque.y();
      out.tz[i - o] = 0 + l.torque.z();
      out.rolling[i - o] = 0 + l.rolling;
      l = {};
    }
    return;
  }
  if (!hooks) {
    apply_gravity(begin, end, out);
  } else if (!in_store) {
    for (std::size_t i = begin; i < end; ++i) {
      out.fx[i - o] = m_store.force.x[i];
      out.fy[i - o] = m_store.force.y[i];
      out.fz[i - o] = m_store.force.z[i];
      out.tx[i - o] = m_store.torque.x[i];
      out.ty[i - o] = m_store.torque.y[i];
      out.tz[i - o] = m_store.torque.z[i];
      out.rolling[i - o] = m_store.rolling_torque[i];
    }
  }
  for (std::size_t i = begin; i < end; ++i) {
    contact::kernel_load& l = ring[i];
    out.fx[i - o] += l.force.x();
    out.fy[i - o] += l.force.y();
    out.fz[i - o] += l.force.z();
    out.tx[i - o] += l.torque.x();
    out.ty[i - o] += l.torque.y();
    out.tz[i - o] += l.torque.z();
    out.rolling[i - o] += l.rolling;
    l = {};
  }
}

/// The step's second half kick of particles [begin, end), whose forces are final, then their
/// fault scan, added to `scan`; with `drift_ahead`, if the scan found nothing, the next step's
/// half kick and drift, which drift_blocks() would do, and the count of those that moved
/// skin/2. The wall time of the kicks added to `kick_seconds`, of the scan to `scan_seconds`
/// [s].
template <class Policies>
void simulation<Policies>::kick_and_scan(std::size_t begin, std::size_t end, bool bounds, ahead_mode ahead,
                                         fault_scan& scan, double& kick_seconds, double& scan_seconds,
                                         const force_columns* columns) {
  using clock = std::chrono::steady_clock;
  const real dt = m_params.time_step;
  const auto t_loads = clock::now();
  kick(0.5 * dt, begin, end, columns);
  const auto t_kick = clock::now();
  const fault_scan found = scan_faults(m_store, m_params, begin, end, bounds);
  scan.non_finite_bits |= found.non_finite_bits;
  scan.beyond += found.beyond;
  const auto t_scan = clock::now();
  kick_seconds += seconds_between(t_loads, t_kick);
  scan_seconds += seconds_between(t_kick, t_scan);
  if (ahead == ahead_mode::none) return;
  // A particle the scan caught keeps this step's state, for check_faults() to name it.
  if (found.non_finite_bits != 0 || found.beyond != 0) {
    scan.drift_skipped = true;
    if (columns) copy_to_store(*columns, begin, end);  // the step's forces, as step() leaves them
    return;
  }
  kick(0.5 * dt, begin, end, columns);
  m_integrator.drift(m_store, dt, begin, end);
  if (ahead != ahead_mode::exact_only)
    scan.largest_speed2 = std::max(
        scan.largest_speed2, largest_norm2(m_store.velocity.x.data(), m_store.velocity.y.data(),
                                           m_store.velocity.z.data(), nullptr, nullptr, nullptr, begin, end));
  if (ahead != ahead_mode::bound) scan.drifted_beyond += m_list.moved_beyond_half_skin(m_store, begin, end);
  if (ahead == ahead_mode::exact)
    scan.largest_move2 = std::max(scan.largest_move2, m_list.largest_move2(m_store, begin, end));
  kick_seconds += seconds_between(t_scan, clock::now());
}

/// The integrator's half kick by h of particles [begin, end), from the store's forces or from
/// `columns`.
template <class Policies>
void simulation<Policies>::kick(real h, std::size_t begin, std::size_t end, const force_columns* columns) {
  if constexpr (integrate::ColumnKickIntegrator<integrator>) {
    if (columns) {
      m_integrator.kick(m_store, h, begin, end, columns->from(begin));
      return;
    }
  }
  m_integrator.kick(m_store, h, begin, end);
}

/// Particles [begin, end)'s forces and torques from `columns` into the store.
template <class Policies>
void simulation<Policies>::copy_to_store(const force_columns& c, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    const std::size_t k = i - c.first;
    m_store.force.x[i] = c.fx[k];
    m_store.force.y[i] = c.fy[k];
    m_store.force.z[i] = c.fz[k];
    m_store.torque.x[i] = c.tx[k];
    m_store.torque.y[i] = c.ty[k];
    m_store.torque.z[i] = c.tz[k];
    m_store.rolling_torque[i] = c.rolling[k];
  }
}

}  // namespace granulartriax::simulation
