// SPDX-License-Identifier: MIT
// Shared set-up of the impact tests: one or two spheres, no gravity, measured peak values.
#pragma once

#include <granulartriax/granulartriax.hpp>

#include <algorithm>
#include <cmath>

namespace granulartriax::test {

/// Contact law without damping, for the Hertz impact tests.
struct undamped_policies : simulation::default_policies {
  using contact_law = contact::contact_model<contact::hertz, contact::no_damping, contact::mindlin_no_slip,
                                             contact::constant_torque_rolling>;
};

struct impact_measurement {
  double peak_force = 0;                     ///< [N]
  double peak_overlap = 0;                   ///< [m]
  double contact_time = 0;                   ///< [s]
  vec3 velocity_out = vec3::Zero();          ///< of sphere 0 after the impact [m/s]
  vec3 angular_velocity_out = vec3::Zero();  ///< of sphere 0 after the impact [rad/s]
  double relative_normal_out = 0;            ///< separation speed along the line of centres [m/s]
};

/// A material with E = 1e20 Pa, standing in for a rigid plane (E* = E/(1-nu^2) to 1e-9).
inline material::material rigid_material() { return {"rigid", 1e20, 0.3, 1e4}; }

/// Runs sphere 0 (and sphere 1 if `with_partner`) until they part, measuring peak values.
template <class Sim>
impact_measurement run_impact(Sim& sim, bool with_partner, double max_time) {
  impact_measurement m;
  const auto& p = sim.particles();
  bool touched = false;
  double t0 = 0;
  const auto steps = static_cast<std::size_t>(max_time / sim.time_step());
  for (std::size_t s = 0; s < steps; ++s) {
    sim.step();
    const bool touching = sim.pair_stats().contacts + sim.wall_stats().contacts > 0;
    if (touching) {
      if (!touched) t0 = sim.time() - sim.time_step();
      touched = true;
      double overlap = 0;
      if (with_partner)
        overlap = p.radius[0] + p.radius[1] - (p.position(1) - p.position(0)).norm();
      else
        overlap = p.radius[0] - sim.plane(0).distance(p.position(0));
      m.peak_overlap = std::max(m.peak_overlap, overlap);
      m.peak_force = std::max(m.peak_force, p.force(0).norm());
    } else if (touched) {
      // Contact ended during the last step: interpolate nothing, the step is tiny.
      m.contact_time = sim.time() - sim.time_step() - t0;
      break;
    }
  }
  m.velocity_out = p.velocity(0);
  m.angular_velocity_out = p.angular_velocity(0);
  if (with_partner) {
    const vec3 n = (p.position(0) - p.position(1)).normalized();
    m.relative_normal_out = (p.velocity(0) - p.velocity(1)).dot(n);
  } else {
    m.relative_normal_out = p.velocity(0).dot(sim.plane(0).normal);
  }
  return m;
}

}  // namespace granulartriax::test
