// SPDX-License-Identifier: MIT
// Ties the clamped rings of a membrane to the platens: the rings move with the platens' velocity.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace granulartriax::membrane {

/// Sets the velocity [m/s] of every particle carrying any of the flags `group` (e.g.
/// group_top_ring) and zeroes its spin; returns how many there were. Particles flagged
/// group_fixed keep that velocity: the integrator does not kick them.
inline std::size_t set_group_velocity(storage::particle_store& s, std::uint32_t group, const vec3& v) {
  std::size_t count = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!(s.groups[k] & group)) continue;
    s.velocity.set(k, v);
    s.angular_velocity.set(k, vec3::Zero());
    ++count;
  }
  return count;
}

/// Gives the top ring the top platen's velocity [m/s] (a constant-rate platen needs only this).
inline std::size_t set_top_ring_velocity(storage::particle_store& s, const vec3& platen_velocity) {
  return set_group_velocity(s, storage::group_top_ring, platen_velocity);
}

/// Clamps the membrane's end rings to two plane walls of `sim`: now and at every later step (a
/// force hook) the bottom ring takes the velocity of plane `bottom_plane` and the top ring that
/// of plane `top_plane`, so they follow a platen whose speed changes (a servo). A platen speed
/// changed between steps reaches its ring one step later, a position lag of dv dt in all.
/// Throws config_error on a plane index out of range, a missing ring, or a ring particle that is
/// not group_fixed (the integrator would move it by its forces instead). `apply_now = false`
/// only installs the hook (a simulation restored from a checkpoint has its velocities already).
template <class Sim>
void tie_rings_to_platens(Sim& sim, std::size_t bottom_plane, std::size_t top_plane, bool apply_now = true) {
  const std::string who = "granulartriax::membrane::tie_rings_to_platens: ";
  if (bottom_plane >= sim.planes() || top_plane >= sim.planes())
    throw config_error(who + "plane index " +
                       std::to_string(bottom_plane >= sim.planes() ? bottom_plane : top_plane) +
                       " is out of range: the simulation has " + std::to_string(sim.planes()) + " planes");
  const storage::particle_store& s = sim.particles();
  for (const std::uint32_t ring :
       {std::uint32_t(storage::group_bottom_ring), std::uint32_t(storage::group_top_ring)}) {
    std::size_t count = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (!(s.groups[k] & ring)) continue;
      ++count;
      if (!(s.groups[k] & storage::group_fixed))
        throw config_error(who + "ring particle " + std::to_string(s.id[k]) + " is not flagged group_fixed");
    }
    if (count == 0)
      throw config_error(who + std::string(ring == storage::group_bottom_ring
                                               ? "no particle carries group_bottom_ring"
                                               : "no particle carries group_top_ring"));
  }
  auto tie = [bottom_plane, top_plane](Sim& sm) {
    set_group_velocity(sm.particles(), storage::group_bottom_ring, sm.plane(bottom_plane).velocity);
    set_group_velocity(sm.particles(), storage::group_top_ring, sm.plane(top_plane).velocity);
  };
  if (apply_now) tie(sim);
  sim.add_force_hook(tie, "ties");
}

}  // namespace granulartriax::membrane
