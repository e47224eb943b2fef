// SPDX-License-Identifier: MIT
// The ConfinementPolicy role as a C++20 concept.
#pragma once

#include <granulartriax/core/types.hpp>

#include <concepts>

namespace granulartriax::confinement {

/// ConfinementPolicy: applies a confining pressure to a simulation.
/// Requirements on `T c` for a simulation type `Sim`:
///  - `c.install(sim)`: registers what the policy needs (force hooks, walls) once, before the run;
///  - `c.target_pressure()`: P [Pa], the pressure asked for;
///  - `c.applied_pressure(sim)`: the pressure applied now [Pa] (ramped, as the policy defines it).
/// Models: radial_body_force (the paper's eq. 6-8), servo_cylinder (a rigid wall held at P),
/// follower_pressure (P on the membrane's own triangulated surface).
template <class T, class Sim>
concept ConfinementPolicy = requires(T c, const T cc, Sim& sim, const Sim& csim) {
  c.install(sim);
  { cc.target_pressure() } -> std::convertible_to<real>;
  { cc.applied_pressure(csim) } -> std::convertible_to<real>;
};

} // namespace granulartriax::confinement
