// SPDX-License-Identifier: MIT
// The lane pair kernel: particle-particle contacts over a half Verlet list, gathered into
// batches on which the law runs lane_width at a time (detail/avx512.hpp: 8 entries at a time).
#pragma once

#ifndef GRANULARTRIAX_CONTACT_PUBLIC_HEADER
#define GRANULARTRIAX_CONTACT_PUBLIC_HEADER
#endif

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_batch.hpp>
#include <granulartriax/contact/detail/avx512.hpp>
#include <granulartriax/contact/kernel_loads.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/contact/pair_geometry.hpp>
#include <granulartriax/core/assert.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/concepts.hpp>

#include <experimental/simd>

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace granulartriax::contact {

/// Whether this build has the vector distance test and gather (AVX-512 with VL, and BMI2), which
/// read the particles packed by pack_particles(); without them a simulation does not pack.
inline constexpr bool packed_kernels = std::same_as<detail::simd_tag, detail::avx512_tag>;

/// pair_forces_scalar() with the law in its lane form: the touching pairs are gathered into a
/// batch, the law runs on lane_width of them at a time, and the results are added to `out`,
/// `stats` and `history` (Law::history_size reals per entry of the list) in the scalar kernel's
/// order, so that every sum rounds as there.
/// Without fused multiply-adds (builds without -march=native) the result is the scalar kernel's
/// bit for bit (tests/unit/contact/test_pair_kernel_lanes.cpp checks it); with them, they differ by rounding.
///
/// The distance test does not branch on its result: about 40 % of the list's entries do not
/// touch, in no order a predictor could learn, and a mispredicted test has first waited for its
/// neighbour's load. It writes
/// every entry into the next free slot of the batch and counts the slot only if the pair
/// touches; a second pass gathers the rest of what the law needs of the touching pairs, from
/// lines the test has just brought in. (The same done to the additions afterwards, selects
/// instead of the branch on a new row, was slower: bench/README.md, "What did not pay".)
///
/// With `on_final`, the kernel walks the list a chunk (List::window_chunk entries) at a
/// time; entering a chunk whose window starts above the last one's, it first adds in what it
/// holds (the batch, the open row's sums) and calls on_final(window_lo): every particle below
/// has all of this call's contributions in `out`.
template <LaneContactLaw Law, KernelParticles P, neighbour::NeighbourList List, KernelLoads L = kernel_load*,
          class Final = no_flush>
void pair_forces_lanes(const P& p, const List& list, real* history, const material::material_table& materials,
                       const Law& law, real dt, std::size_t row_begin, std::size_t row_end, const L& out,
                       kernel_stats& stats, Final&& on_final = {}) {
  constexpr std::size_t hs = Law::history_size;
  using batch_t = contact_batch<hs>;
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  kernel_stats st = stats;
  batch_t batch;
  // The vector paths of this build (detail/avx512.hpp), or none.
  constexpr detail::simd_tag simd{};

  // The row whose sums are open, and its sums: added to out[row] once its last contact is in.
  // Rows without a contact add nothing: their sums are +0, and out[] starts at +0 and so never
  // holds -0, for which adding +0 would not be the identity.
  std::size_t row = row_begin;
  vec3 row_force = vec3::Zero(), row_torque = vec3::Zero();
  real row_rolling = 0;
  const auto run_batch = [&]() {
    const bool new_worst = batch.evaluate(law, table, dt, st.worst_overlap_ratio);
    // Locals, so that the sums and the pointers stay in registers rather than being read back
    // through the captured variables after every store. The row's sums and each j's share are
    // load lines of eight reals (one vector with AVX-512): the same additions, in the same
    // order, as one real at a time.
    namespace stdx = std::experimental;
    batch_t& b = batch;
    const L loads = out;
    real* const hist = history;
    std::size_t open = row;
    load_line sum_i([&](auto f) {
      constexpr int c = f;
      return c < 3 ? row_force[c] : c < 6 ? row_torque[c - 3] : c == 6 ? row_rolling : real(0);
    });
    kernel_stats s = st;
    // 8 pairs at a time where the build has the vector path (detail::add_loads), then one at a
    // time.
    std::size_t m = detail::add_loads<batch_t, hs>(simd, b, loads, hist, open, sum_i);
    for (; m < b.size; ++m) {
      const index_t i = b.row[m], j = b.other[m], k = b.entry[m];
      if (i != open) {
        real* li = loads[open].data();
        (load_line(li, stdx::vector_aligned) + sum_i).copy_to(li, stdx::vector_aligned);
        sum_i = 0;
        open = i;
      }
      // What i and j receive, as their load lines; j gets -f (x - f is x + (-f) bit for bit
      // for every f but a NaN, whose sign bit differs; a NaN stops the run at the fault scan).
      constexpr std::size_t to_i[7] = {batch_t::fx,  batch_t::fy,  batch_t::fz,       batch_t::tix,
                                       batch_t::tiy, batch_t::tiz, batch_t::rolling_i};
      constexpr std::size_t to_j[7] = {batch_t::fx,  batch_t::fy,  batch_t::fz,       batch_t::tjx,
                                       batch_t::tjy, batch_t::tjz, batch_t::rolling_j};
      sum_i += load_line([&](auto f) {
        constexpr int c = f;
        return c < 7 ? b.out[to_i[c]][m] : real(0);
      });
      real* lj = loads[j].data();
      (load_line(lj, stdx::vector_aligned) + load_line([&](auto f) {
         constexpr int c = f;
         return c < 3 ? -b.out[to_j[c]][m] : c < 7 ? b.out[to_j[c]][m] : real(0);
       })).copy_to(lj, stdx::vector_aligned);
      for (std::size_t c = 0; c < hs; ++c) hist[std::size_t(k) * hs + c] = b.in[batch_t::history + c][m];
    }
    // Most batches hold no new worst overlap (evaluate() says so): they only add their count.
    if (new_worst) {
      for (std::size_t w = 0; w < batch.size; ++w)
        s.record(batch.out[batch_t::overlap][w],
                 std::min(batch.in[batch_t::radius_i][w], batch.in[batch_t::radius_j][w]), batch.row[w],
                 batch.other[w]);
    } else {
      s.contacts += batch.size;
    }
    row = open;
    row_force = vec3(sum_i[0], sum_i[1], sum_i[2]);
    row_torque = vec3(sum_i[3], sum_i[4], sum_i[5]);
    row_rolling = sum_i[6];
    st = s;
    batch.size = 0;
  };

  // The entries of rows [row_begin, row_end) in one loop, each with its row from list.owners:
  // a loop per row ends after each row's 3-4 entries on a branch no predictor learns. At
  // N = 20,000 this ran 1.10x faster; at 5,000 the same (bench/README.md, "What paid").
  GRANULARTRIAX_ASSERT(list.owners.size() == list.neighbours.size(),
                       "pair_forces_lanes: the list's owners are not indexed (verlet_list::index_owners())");
  const index_t* own = list.owners.data();
  index_t k = row_begin < row_end ? off[row_begin] : 0;
  const index_t k_end = row_begin < row_end ? off[row_end] : 0;
  constexpr bool tell = !std::same_as<std::remove_cvref_t<Final>, no_flush>;
  constexpr std::size_t chunk = List::window_chunk;
  GRANULARTRIAX_ASSERT(!tell || list.window_lo.size() == (list.size() + chunk - 1) / chunk,
                       "pair_forces_lanes: the list's windows are not indexed (verlet_list::index_owners())");
  if constexpr (std::same_as<L, load_ring>)
    GRANULARTRIAX_ASSERT(out.mask + 1 >= list.window_span(),
                         "pair_forces_lanes: the load ring has fewer lines than the list's window_span()");
  // The chunk entered last, and the bound on_final was last called with.
  std::size_t entered_chunk = ~std::size_t(0), told = 0;
  // The particles as the vector passes read them (none on the portable path), and their packing
  // into the window chunk by chunk (store_particles with a window on the AVX-512 path).
  const packed_particles pos = detail::packed_view(simd, p);
  detail::window_packing<detail::simd_tag, P> packing(p, pos, list, k, k_end);
  while (k < k_end) {
    index_t k_stop = k_end;
    if (tell || packing.active()) {
      const std::size_t c = k / chunk;
      k_stop = static_cast<index_t>(std::min<std::size_t>(k_end, (c + 1) * chunk));
      if (c != entered_chunk) {
        entered_chunk = c;
        if constexpr (tell) {
          // Entering a chunk whose window starts higher: no later entry reads a particle below
          // it, so once the batch and the open row's sums are in, those particles are final.
          const std::size_t bound = list.window_lo[c];
          if (bound > told) {
            if (batch.size > 0) run_batch();
            if (row < bound) {
              // Its last add: run_batch() would add it at the next row. The sums become +0,
              // which added to any line later leaves it as it is (a line never holds -0).
              kernel_load& li = out[row];
              li.force += row_force;
              li.torque += row_torque;
              li.rolling += row_rolling;
              row_force = vec3::Zero();
              row_torque = vec3::Zero();
              row_rolling = 0;
            }
            on_final(bound);
            told = bound;
          }
        }
        packing.enter(p, list, c);
      }
    }
    // The distance test, into free slots [first, n) of the batch, until the entries, the batch
    // or the list's chunk run out. Entries that do not touch get their history reset, by a mask.
    const std::size_t first = batch.size;
    std::size_t n = first;
    // 8 entries at a time where the particles are packed (detail::distance_test), then one at a
    // time.
    n = detail::distance_test<batch_t, hs>(simd, pos, own, nb, k, k_stop, k_end, history, batch, n);
    for (; k < k_stop && n < batch_t::capacity; ++k) {
      const index_t i = own[k], j = nb[k];
      vec3 dx;
      real d2, sum;
      const bool touch = touching(p[i], p[j], dx, d2, sum);
      batch.row[n] = i;
      batch.other[n] = j;
      batch.entry[n] = k;
      batch.put_distance(n, dx, d2, sum);
      n += touch;
      // h & mask: compilers turn the select `touch ? h : 0` back into a branch around a store.
      const std::uint64_t keep = std::uint64_t(0) - std::uint64_t(touch);
      real* h = history + std::size_t(k) * hs;
      for (std::size_t c = 0; c < hs; ++c)
        h[c] = std::bit_cast<real>(std::bit_cast<std::uint64_t>(h[c]) & keep);
    }
    // What the law needs of the touching pairs found: 8 at a time where the particles are
    // packed, from two 8 x 8 transposes (detail::gather), then one at a time.
    std::size_t m = detail::gather<batch_t, hs>(simd, pos, p, batch, first, n, history, nmat);
    for (; m < n; ++m) {
      const auto& a = p[batch.row[m]];
      const auto& b = p[batch.other[m]];
      batch.put_particles(m, a, b, static_cast<index_t>(a.material * nmat + b.material),
                          history + std::size_t(batch.entry[m]) * hs);
    }
    batch.size = n;
    if (batch.full()) run_batch();
  }
  run_batch();
  if (row < row_end) {
    kernel_load& li = out[row];
    li.force += row_force;
    li.torque += row_torque;
    li.rolling += row_rolling;
  }
  stats = st;
}

}  // namespace granulartriax::contact
