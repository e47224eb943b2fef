// SPDX-License-Identifier: MIT
// The pair contacts of a simulation one by one, with their forces: for records, contact dumps and
// the unbalanced-force ratio (outside the time step; the kernel itself keeps no per-contact force).
#pragma once

#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace granulartriax::simulation {

/// One pair contact as seen now.
struct contact_view {
  index_t i = 0, j = 0;       ///< store slots of the two particles
  vec3 point;                 ///< contact point, at lever_i from i along -normal [m]
  vec3 normal;                ///< unit normal from j to i [-]
  real overlap = 0;           ///< [m]
  vec3 force;                 ///< force on i [N] (j receives minus it)
  real normal_force = 0;      ///< force . normal [N]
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
  const auto& law = sim.law();
  const auto& materials = sim.materials();
  std::array<real, hs == 0 ? 1 : hs> history{};
  for (std::size_t i = 0; i + 1 < list.offsets.size(); ++i) {
    for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const index_t j = list.neighbours[k];
      const vec3 dx = s.position(i) - s.position(j);
      const real sum = s.radius[i] + s.radius[j];
      const real d2 = dx.squaredNorm();
      if (d2 >= sum * sum || d2 == 0) continue;
      const real d = std::sqrt(d2);
      contact::contact_geometry g;
      g.normal = dx / d;
      g.overlap = sum - d;
      g.radius = s.radius[i] * s.radius[j] / sum;
      g.mass = 1 / (s.inv_mass[i] + s.inv_mass[j]);
      g.lever_i = s.radius[i] - 0.5 * g.overlap;
      g.lever_j = s.radius[j] - 0.5 * g.overlap;
      const vec3 v_rel = s.velocity(i) - s.velocity(j) -
                         (g.lever_i * s.angular_velocity(i) + g.lever_j * s.angular_velocity(j)).cross(g.normal);
      std::copy_n(list.history.data() + static_cast<std::size_t>(k) * hs, hs, history.data());
      const contact::contact_result r =
          law.evaluate(materials.constants(s.material[i], s.material[j]), g, v_rel, sim.time_step(), history.data());
      contact_view c;
      c.i = static_cast<index_t>(i);
      c.j = j;
      c.normal = g.normal;
      c.point = s.position(i) - g.lever_i * g.normal;
      c.overlap = g.overlap;
      c.force = r.force;
      c.normal_force = r.force.dot(g.normal);
      visit(static_cast<const contact_view&>(c));
    }
  }
}

} // namespace granulartriax::simulation
