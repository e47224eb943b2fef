// SPDX-License-Identifier: MIT
// The scalar pair kernel: particle-particle contacts over a half Verlet list, one at a time (any
// ContactLaw, and the reference the lane kernel is compared with).
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/kernel_loads.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/contact/pair_geometry.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/concepts.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <type_traits>

namespace granulartriax::contact {

/// Contacts of rows [row_begin, row_end) of the half list, one at a time. `history` holds
/// Law::history_size reals per entry of the list, laid out as its entries (pair_history::data());
/// the history of entries that do not touch is reset, so a contact that opens and closes again
/// starts with a fresh spring. Particle i's sums are kept in registers over its row and added to
/// `out[i]` once; each j receives its share per contact. `on_final(q)` as in pair_forces(), at
/// the start of each row whose first entry opens a new chunk of the list (so a load ring must
/// hold two chunks' windows: the row may run into the next chunk).
template <ContactLaw Law, KernelParticles P, neighbour::NeighbourList List, KernelLoads L = kernel_load*,
          class Final = no_flush>
void pair_forces_scalar(const P& p, const List& list, real* history,
                        const material::material_table& materials, const Law& law, real dt,
                        std::size_t row_begin, std::size_t row_end, const L& out, kernel_stats& stats,
                        Final&& on_final = {}) {
  constexpr std::size_t hs = Law::history_size;
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  kernel_stats st = stats;  // a local copy stays in registers
  constexpr bool tell = !std::same_as<std::remove_cvref_t<Final>, no_flush>;
  constexpr std::size_t chunk = List::window_chunk;
  std::size_t told_chunk = ~std::size_t(0);

  for (std::size_t i = row_begin; i < row_end; ++i) {
    if constexpr (tell) {
      // Rows before i are added in; from entry off[i] on, the entries read only particles of
      // their chunks' windows, which do not reach below this chunk's.
      const std::size_t c = std::size_t(off[i]) / chunk;
      if (c != told_chunk && c < list.window_lo.size()) {
        on_final(std::size_t(list.window_lo[c]));
        told_chunk = c;
      }
    }
    const auto& a = p[i];
    const material::pair_constants* row = table + a.material * nmat;
    vec3 force_i = vec3::Zero(), torque_i = vec3::Zero();
    real rolling_i = 0;
    for (index_t k = off[i]; k < off[i + 1]; ++k) {
      const index_t j = nb[k];
      const auto& b = p[j];
      vec3 dx;
      real d2, sum;
      if (!touching(a, b, dx, d2, sum)) {
        for (std::size_t c = 0; c < hs; ++c) history[k * hs + c] = 0;
        continue;
      }
      vec3 v_rel;
      const contact_geometry g = pair_geometry(a, b, dx, d2, sum, v_rel);
      const contact_result r = law.evaluate(row[b.material], g, v_rel, dt, history + k * hs);
      force_i += r.force;
      torque_i += r.torque_i;
      rolling_i += r.rolling_i;
      kernel_load& lj = out[j];
      lj.force -= r.force;
      lj.torque += r.torque_j;
      lj.rolling += r.rolling_j;
      st.record(g.overlap, std::min(a.radius, b.radius), static_cast<index_t>(i), j);
    }
    kernel_load& li = out[i];
    li.force += force_i;
    li.torque += torque_i;
    li.rolling += rolling_i;
  }
  stats = st;
}

}  // namespace granulartriax::contact
