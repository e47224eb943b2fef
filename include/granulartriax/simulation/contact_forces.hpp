// SPDX-License-Identifier: MIT
// The pair contacts of a simulation one by one, with their forces: for records, contact dumps and
// the unbalanced-force ratio (outside the time step; the kernel itself keeps no per-contact force).
#pragma once

#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/contact/pair_geometry.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <array>
#include <cstddef>

namespace granulartriax::simulation {

/// One pair contact as seen now.
struct contact_view {
  index_t i = 0, j = 0;   ///< store slots of the two particles
  vec3 point;             ///< contact point, at lever_i from i along -normal [m]
  vec3 normal;            ///< unit normal from j to i [-]
  real overlap = 0;       ///< [m]
  vec3 force;             ///< force on i [N] (j receives minus it)
  real normal_force = 0;  ///< force . normal [N]
};

/// Calls visit(const contact_view&) for every touching pair of the neighbour list of `sim`
/// (after at least one step or prepare()). The force is the simulation's contact law evaluated
/// on the present positions and velocities, with a copy of each contact's tangential history:
/// nothing of the simulation changes, and the force differs from the one of the last step only
/// by one step's increment of the tangential spring.
template <class Sim, class Visit>
void for_each_contact(const Sim& sim, Visit&& visit) {
  constexpr std::size_t hs = Sim::history_size;
  const auto& s = sim.particles();
  const auto& list = sim.neighbours();
  const real* stored = sim.contact_history().data();
  const auto& law = sim.law();
  const auto& materials = sim.materials();
  std::array<real, hs == 0 ? 1 : hs> history{};
  // The particles and the geometry as the pair kernels see them (contact/pair_geometry.hpp).
  const contact::store_particles p(s);
  for (std::size_t i = 0; i + 1 < list.offsets.size(); ++i) {
    const contact::kernel_particle a = p[i];
    for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const index_t j = list.neighbours[k];
      const contact::kernel_particle b = p[j];
      vec3 dx;
      real d2, sum;
      if (!contact::touching(a, b, dx, d2, sum) || d2 == 0) continue;
      vec3 v_rel;
      const contact::contact_geometry g = contact::pair_geometry(a, b, dx, d2, sum, v_rel);
      std::copy_n(stored + static_cast<std::size_t>(k) * hs, hs, history.data());
      const contact::contact_result r = law.evaluate(materials.constants(a.material, b.material), g, v_rel,
                                                     sim.time_step(), history.data());
      contact_view c;
      c.i = static_cast<index_t>(i);
      c.j = j;
      c.normal = g.normal;
      c.point = contact::contact_point(a.position, g);
      c.overlap = g.overlap;
      c.force = r.force;
      c.normal_force = r.force.dot(g.normal);
      visit(static_cast<const contact_view&>(c));
    }
  }
}

}  // namespace granulartriax::simulation
