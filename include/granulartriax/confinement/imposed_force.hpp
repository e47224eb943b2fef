// SPDX-License-Identifier: MIT
// imposed_force: the ConfinementPolicy members a confinement that imposes its force shares.
#pragma once

#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/types.hpp>

namespace granulartriax::confinement {

/// A policy that imposes a force (radial_body_force, follower_pressure) derives from this: it adds
/// nothing to the simulation before the force acts, needs nothing after a run of steps, holds P by
/// construction, and has no state of its own beyond what install() recomputes. Its checkpoint part
/// is one placeholder real, 0, where servo_cylinder keeps its measured pressure: the layout is the
/// same for every built-in policy.
struct imposed_force {
  static constexpr bool follows_every_step = false;

  template <class Sim>
  void prepare(Sim&, const confinement_frame&) {}
  template <class Sim>
  void after_steps(Sim&) {}
  template <class Sim>
  [[nodiscard]] bool holds_pressure(const Sim&, real) const {
    return true;
  }
  void save(binary_writer& w) const { w.put<real>(0); }
  void load(binary_reader& r) { (void)r.get<real>("servo pressure"); }
};

}  // namespace granulartriax::confinement
