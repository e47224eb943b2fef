// SPDX-License-Identifier: MIT
// The bond kernel: evaluates every bond of a list with a bond law and adds the forces and
// torques to the particle store, in an order that does not depend on the thread count.
#pragma once

#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/bond/concepts.hpp>
#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/threads.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::bond {

/// Evaluates the bonds of a bond_list with the law `Law` and accumulates their forces and
/// torques into a particle store. Two passes: (1) each bond computes its force and torques from
/// the store (springs updated, the force on i kept in the list for listings) and adds them to a
/// sum per particle, in increasing bond order; (2) each particle adds its sum to the store. On
/// several threads, thread k takes the k-th contiguous range of bonds: a particle whose bonds
/// all lie in one range is summed by that thread as on one thread; a particle whose bonds lie in
/// more than one range (a few at each range's ends) is summed in pass 2 from the bonds' own
/// slots, in the same increasing order. So every particle's sum is the same sequence of additions for 1, 2 or
/// n threads, and the results are bitwise identical. The particle-to-bond incidence (CSR) is
/// rebuilt only when the list or the store size changed (after a re-sort, say), and the split of
/// the bonds into ranges only then or when the thread count changes (each such call allocates;
/// alternating thread counts would allocate on every call); otherwise apply() does not allocate.
/// \tparam Law a BondLaw (linear_bond)
template <BondLaw Law>
class bond_forces {
public:
  /// Below this many bonds apply() stays on one thread (a parallel region costs more).
  static constexpr std::size_t parallel_threshold = 4096;

  /// Takes the law after validating it (config_error naming the parameter).
  explicit bond_forces(Law law = {}) : m_law(std::move(law)) { m_law.validate(); }

  [[nodiscard]] const Law& law() const noexcept { return m_law; }

  /// Adds the force and torque of every bond of `bonds` to `s.force` and `s.torque`, advancing
  /// each tangential spring by one step `dt` [s]. `threads` >= 1 OpenMP threads are used for
  /// lists of at least parallel_threshold bonds.
  void apply(storage::particle_store& s, bond_list& bonds, real dt, int threads = 1) {
    const std::size_t nb = bonds.size();
    if (nb == 0) return;
    if (bonds.version() != m_version || s.size() != m_particles || nb != m_bonds) rebuild(s, bonds);
#ifdef _OPENMP
    const int t = threads > 1 && nb >= parallel_threshold ? threads : 1;
#else
    const int t = 1;  // no threads: the ranges would only add the second pass's gathers
    (void)threads;
#endif
    if (t > 1 && t != m_split_threads) split(t);
    // A call that threw (a failed assertion, in a build without OpenMP: inside a parallel region
    // a throw ends the program) may have left part of its sums behind.
    if (m_sums_dirty) std::fill(m_sums.begin(), m_sums.end(), real(0));
    m_sums_dirty = true;
    if (t == 1)
      run<true>(s, bonds, dt, 1);
    else
      run<false>(s, bonds, dt, t);
    m_sums_dirty = false;
  }

private:
  /// apply() on t threads. Pass 1 adds each bond's share into a sum per particle (m_sums), in
  /// increasing bond order. OneThread: into particle i's own row. Several: into the row m_sink
  /// gives, the particle's own unless its bonds lie in more than one range (then the range's
  /// spare row n + range, never read), and then the bond's torques also go to its slots, which
  /// pass 2 reads for such particles.
  template <bool OneThread>
  void run(storage::particle_store& s, bond_list& bonds, real dt, int t) {
    const std::size_t nb = bonds.size();
    const index_t* bi = bonds.first_data();
    const index_t* bj = bonds.second_data();
    const real* rest = bonds.rest_data();
    real* spring = bonds.spring_data();
    real* force = bonds.force_data();
    real* torque = m_torque.data();
    const real* px = s.position.x.data();
    const real* py = s.position.y.data();
    const real* pz = s.position.z.data();
    const real* vx = s.velocity.x.data();
    const real* vy = s.velocity.y.data();
    const real* vz = s.velocity.z.data();
    const real* wx = s.angular_velocity.x.data();
    const real* wy = s.angular_velocity.y.data();
    const real* wz = s.angular_velocity.z.data();
    const real* rad = s.radius.data();
    const Law& law = m_law;
    real* sums = m_sums.data();
    const index_t* sink = m_sink.data();
    const std::size_t np = m_offsets.size() - 1;
    // Bond b's force on i (on j: minus it) and torques on i and j, into the sums (and the slots).
    const auto put = [&](std::size_t b, index_t i, index_t j, real f0, real f1, real f2, real ti0, real ti1,
                         real ti2, real tj0, real tj1, real tj2) {
      force[3 * b] = f0;
      force[3 * b + 1] = f1;
      force[3 * b + 2] = f2;
      std::size_t row_i = i, row_j = j;
      if constexpr (!OneThread) {
        row_i = sink[2 * b];
        row_j = sink[2 * b + 1];
        if (row_i >= np || row_j >= np) {  // a particle summed in pass 2: rare, predicted
          real* tq = torque + 6 * b;
          tq[0] = ti0;
          tq[1] = ti1;
          tq[2] = ti2;
          tq[3] = tj0;
          tq[4] = tj1;
          tq[5] = tj2;
        }
      }
      real* si = sums + 6 * row_i;
      real* sj = sums + 6 * row_j;
      si[0] += f0;
      si[1] += f1;
      si[2] += f2;
      si[3] += ti0;
      si[4] += ti1;
      si[5] += ti2;
      sj[0] -= f0;
      sj[1] -= f1;
      sj[2] -= f2;
      sj[3] += tj0;
      sj[4] += tj1;
      sj[5] += tj2;
    };

    const std::size_t* off = m_offsets.data();
    const std::uint64_t* entry = m_entries.data();
    real* fx = s.force.x.data();
    real* fy = s.force.y.data();
    real* fz = s.force.z.data();
    real* tx = s.torque.x.data();
    real* ty = s.torque.y.data();
    real* tz = s.torque.z.data();
#pragma omp parallel num_threads(t) if (t > 1)
    {
      const team_place place = this_team_place();
      const int thread = place.thread, team = place.size;
      // Pass 1 over ranges of bonds [first, last) (bond_range()), range k by thread k (by thread
      // k mod the team's size, should OpenMP give fewer threads than asked): each bond's force to
      // its slots and its share to its particles' sums; lane_width bonds at a time when the law
      // has a lane form, the rest one at a time.
      for (int range = thread; range < t; range += team) {
        const auto [first, last] = bond_range(nb, range, t);
        if constexpr (!OneThread)  // the range's spare row: cleared, kept finite (never read)
          for (int c = 0; c < 6; ++c)
            sums[6 * (np + static_cast<std::size_t>(range)) + static_cast<std::size_t>(c)] = 0;
        std::size_t scalar_from = first;
        if constexpr (LaneBondLaw<Law> && lane_width > 1) {
          namespace stdx = std::experimental;
          scalar_from = first + (last - first) / lane_width * lane_width;
          for (std::size_t b0 = first; b0 < scalar_from; b0 += lane_width) {
            const index_t* I = bi + b0;
            const index_t* J = bj + b0;
            const auto at = [](const real* field, const index_t* idx) {
              return lane([&](auto l) { return field[idx[l]]; });
            };
            const auto diff = [&](const real* field) { return at(field, I) - at(field, J); };
            const lane3 dx{diff(px), diff(py), diff(pz)};
            const lane d = stdx::sqrt(dot(dx, dx));
            GRANULARTRIAX_ASSERT(stdx::all_of(d > lane(0)),
                                 "bond_forces: two bonded particles sit at the same position");
            bond_geometry_lanes g;
            g.normal = {dx.x / d, dx.y / d, dx.z / d};
            g.length = d;
            g.rest_length = lane(rest + b0, stdx::element_aligned);
            const lane ri = at(rad, I), rj = at(rad, J);
            g.lever_i = d * ri / (ri + rj);
            g.lever_j = d - g.lever_i;
            const lane3 wi{at(wx, I), at(wy, I), at(wz, I)}, wj{at(wx, J), at(wy, J), at(wz, J)};
            const lane3 v_rel =
                lane3{diff(vx), diff(vy), diff(vz)} - cross(g.lever_i * wi + g.lever_j * wj, g.normal);
            const real* sp = spring + 3 * b0;
            lane3 xi{lane([&](auto l) { return sp[3 * l]; }), lane([&](auto l) { return sp[3 * l + 1]; }),
                     lane([&](auto l) { return sp[3 * l + 2]; })};
            const bond_result_lanes r = law.evaluate_lanes(g, v_rel, dt, xi);
            for (std::size_t l = 0; l < lane_width; ++l) {
              const std::size_t b = b0 + l;
              spring[3 * b] = xi.x[l];
              spring[3 * b + 1] = xi.y[l];
              spring[3 * b + 2] = xi.z[l];
              put(b, I[l], J[l], r.force.x[l], r.force.y[l], r.force.z[l], r.torque_i.x[l], r.torque_i.y[l],
                  r.torque_i.z[l], r.torque_j.x[l], r.torque_j.y[l], r.torque_j.z[l]);
            }
          }
        }
        for (std::size_t b = scalar_from; b < last; ++b) {
          const index_t i = bi[b], j = bj[b];
          const vec3 dx(px[i] - px[j], py[i] - py[j], pz[i] - pz[j]);
          const real d = dx.norm();
          GRANULARTRIAX_ASSERT(d > 0, "bond_forces: two bonded particles sit at the same position");
          bond_geometry g;
          g.normal = dx / d;
          g.length = d;
          g.rest_length = rest[b];
          g.lever_i = d * rad[i] / (rad[i] + rad[j]);
          g.lever_j = d - g.lever_i;
          const vec3 wi(wx[i], wy[i], wz[i]), wj(wx[j], wy[j], wz[j]);
          const vec3 v_rel = vec3(vx[i] - vx[j], vy[i] - vy[j], vz[i] - vz[j]) -
                             (g.lever_i * wi + g.lever_j * wj).cross(g.normal);
          vec3 xi(spring[3 * b], spring[3 * b + 1], spring[3 * b + 2]);
          const bond_result r = law.evaluate(g, v_rel, dt, xi);
          spring[3 * b] = xi.x();
          spring[3 * b + 1] = xi.y();
          spring[3 * b + 2] = xi.z();
          put(b, i, j, r.force.x(), r.force.y(), r.force.z(), r.torque_i.x(), r.torque_i.y(), r.torque_i.z(),
              r.torque_j.x(), r.torque_j.y(), r.torque_j.z());
        }
      }

      // Pass 2 (after a barrier): each particle adds its sum and clears it; one whose bonds lie
      // in more than one range is summed here, its bonds in increasing order. Particles without a bond
      // are left alone: adding +0 to a force of -0 would change it.
      if constexpr (OneThread) {
        for (std::size_t p = 0; p < np; ++p) {
          if (off[p] == off[p + 1]) continue;
          real* sp = sums + 6 * p;
          fx[p] += sp[0];
          fy[p] += sp[1];
          fz[p] += sp[2];
          tx[p] += sp[3];
          ty[p] += sp[4];
          tz[p] += sp[5];
          for (int c = 0; c < 6; ++c) sp[c] = 0;
        }
      } else {
        const std::uint8_t* split_particle = m_split.data();
#pragma omp barrier
#pragma omp for schedule(static)
        for (std::size_t p = 0; p < np; ++p) {
          if (off[p] == off[p + 1]) continue;
          if (!split_particle[p]) {
            real* sp = sums + 6 * p;
            fx[p] += sp[0];
            fy[p] += sp[1];
            fz[p] += sp[2];
            tx[p] += sp[3];
            ty[p] += sp[4];
            tz[p] += sp[5];
            for (int c = 0; c < 6; ++c) sp[c] = 0;
            continue;
          }
          real f[3] = {0, 0, 0}, m[3] = {0, 0, 0};
          for (std::size_t e = off[p]; e < off[p + 1]; ++e) {
            const std::size_t b = static_cast<std::size_t>(entry[e] >> 1);
            const bool second = (entry[e] & 1u) != 0;
            const real sign = second ? -1.0 : 1.0;
            const real* tq = torque + 6 * b + (second ? 3 : 0);
            for (int c = 0; c < 3; ++c) {
              f[c] += sign * force[3 * b + static_cast<std::size_t>(c)];
              m[c] += tq[c];
            }
          }
          fx[p] += f[0];
          fy[p] += f[1];
          fz[p] += f[2];
          tx[p] += m[0];
          ty[p] += m[1];
          tz[p] += m[2];
        }
      }
    }  // omp parallel: one team for both passes
  }

  /// Builds the incidence of particles and bonds: entries (bond << 1 | side) grouped by
  /// particle, bonds in increasing order within each particle.
  void rebuild(const storage::particle_store& s, const bond_list& bonds) {
    const std::size_t n = s.size(), nb = bonds.size();
    for (std::size_t b = 0; b < nb; ++b)
      if (bonds.i(b) >= n || bonds.j(b) >= n)
        throw config_error("granulartriax::bond::bond_forces: bond " + std::to_string(b) +
                           " between particles " + std::to_string(bonds.id_i(b)) + " and " +
                           std::to_string(bonds.id_j(b)) + " refers to a slot beyond the store's " +
                           std::to_string(n) + " particles");
    m_offsets.assign(n + 1, 0);
    for (std::size_t b = 0; b < nb; ++b) {
      ++m_offsets[bonds.i(b) + 1];
      ++m_offsets[bonds.j(b) + 1];
    }
    for (std::size_t p = 1; p <= n; ++p) m_offsets[p] += m_offsets[p - 1];
    m_fill.assign(m_offsets.begin(), m_offsets.end() - 1);
    m_entries.resize(2 * nb);
    for (std::size_t b = 0; b < nb; ++b) {
      m_entries[m_fill[bonds.i(b)]++] = static_cast<std::uint64_t>(b) << 1;
      m_entries[m_fill[bonds.j(b)]++] = (static_cast<std::uint64_t>(b) << 1) | 1u;
    }
    m_torque.resize(6 * nb);  // the per-bond torques of the path on several threads
    m_sums.assign(6 * n, 0);  // (split() adds a spare row per thread)
    m_sums_dirty = false;
    m_split_threads = 0;
    m_version = bonds.version();
    m_particles = n;
    m_bonds = nb;
  }

  /// Thread k's bonds on t threads: whole vectors of lane_width bonds, the rest to the last.
  [[nodiscard]] static std::pair<std::size_t, std::size_t> bond_range(std::size_t nb, int k, int t) {
    const std::size_t blocks = nb / lane_width, tk = static_cast<std::size_t>(k),
                      tt = static_cast<std::size_t>(t);
    const std::size_t first = blocks * tk / tt * lane_width;
    const std::size_t last = k + 1 == t ? nb : blocks * (tk + 1) / tt * lane_width;
    return {first, last};
  }

  /// For t ranges: which particles have bonds in more than one (m_split), and the sums row each
  /// bond adds to on either side (m_sink): the particle's own, or for such a particle the spare
  /// row of the bond's range. (The spare rows sit side by side: only the few bonds of such
  /// particles write them, so the lines they share cost little.)
  void split(int t) {
    const std::size_t n = m_offsets.size() - 1, nb = m_bonds;
    std::vector<int> owner(nb);
    for (int k = 0; k < t; ++k) {
      const auto [first, last] = bond_range(nb, k, t);
      for (std::size_t b = first; b < last; ++b) owner[b] = k;
    }
    m_split.assign(n, 0);
    for (std::size_t p = 0; p < n; ++p)
      if (m_offsets[p] != m_offsets[p + 1])  // entries in increasing bond order: first and last
        m_split[p] = owner[m_entries[m_offsets[p]] >> 1] != owner[m_entries[m_offsets[p + 1] - 1] >> 1];
    m_sink.resize(2 * nb);
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t e = m_offsets[p]; e < m_offsets[p + 1]; ++e) {
        const std::size_t b = static_cast<std::size_t>(m_entries[e] >> 1);
        m_sink[2 * b + (m_entries[e] & 1u)] =
            static_cast<index_t>(m_split[p] ? n + static_cast<std::size_t>(owner[b]) : p);
      }
    m_sums.assign(6 * (n + static_cast<std::size_t>(t)), 0);
    m_sums_dirty = false;
    m_split_threads = t;
  }

  Law m_law;
  std::vector<std::size_t> m_offsets, m_fill;
  std::vector<std::uint64_t> m_entries;
  std::vector<real> m_torque;  // 6 per bond: torque on i, torque on j
  std::vector<real> m_sums;    // 6 per particle, +0 between calls: force, torque; then a spare row per range
  bool m_sums_dirty = false;   // a call did not finish
  std::vector<std::uint8_t> m_split;  // per particle: bonds in more than one range (m_split_threads)
  std::vector<index_t> m_sink;        // per bond, sides i and j: the sums row it adds to
  int m_split_threads = 0;            // the thread count of m_split and m_sink (0: none yet)
  std::uint64_t m_version = std::numeric_limits<std::uint64_t>::max();
  std::size_t m_particles = 0, m_bonds = 0;
};

}  // namespace granulartriax::bond
