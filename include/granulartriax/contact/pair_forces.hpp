// SPDX-License-Identifier: MIT
// Kernel drivers: particle-particle contacts over a half Verlet list, and particle-wall contacts
// (the parts, and pair_forces(), which picks the lane or the scalar pair kernel).
#pragma once

#ifndef GRANULARTRIAX_CONTACT_PUBLIC_HEADER
#define GRANULARTRIAX_CONTACT_PUBLIC_HEADER
#endif

// IWYU pragma: begin_exports
#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_batch.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/kernel_loads.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/contact/pair_geometry.hpp>
#include <granulartriax/contact/pair_history.hpp>
#include <granulartriax/contact/pair_kernel_lanes.hpp>
#include <granulartriax/contact/pair_kernel_scalar.hpp>
#include <granulartriax/contact/wall_forces.hpp>
// IWYU pragma: end_exports
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>  // the default NeighbourList

#include <cstddef>

namespace granulartriax::contact {

/// The pair kernel: contacts of rows [row_begin, row_end) of the half list, added to `out` (the
/// lane form when the law has one, pair_forces_lanes(); else pair_forces_scalar()). `history`
/// holds Law::history_size reals per entry of the list, laid out as its entries and updated in
/// place (pair_history::data()).
///
/// `on_final(q)`, when given, is called with bounds that only grow, at points where every
/// particle below q has received all of this call's contributions (and no later entry reads
/// it): the caller may finish those particles and reuse their lines of a load_ring. Entries
/// read only particles of their chunk's window (NeighbourList: window_lo, window_hi), so a ring
/// of window_span() lines suffices for the lane form, and the largest window_hi[c + 1] -
/// window_lo[c] for the scalar one. The last particles are the caller's to finish after the
/// call.
template <ContactLaw Law, KernelParticles P, neighbour::NeighbourList List, KernelLoads L = kernel_load*,
          class Final = no_flush>
void pair_forces(const P& p, const List& list, real* history, const material::material_table& materials,
                 const Law& law, real dt, std::size_t row_begin, std::size_t row_end, const L& out,
                 kernel_stats& stats, Final&& on_final = {}) {
  if constexpr (LaneContactLaw<Law>)
    pair_forces_lanes(p, list, history, materials, law, dt, row_begin, row_end, out, stats, on_final);
  else
    pair_forces_scalar(p, list, history, materials, law, dt, row_begin, row_end, out, stats, on_final);
}

}  // namespace granulartriax::contact
