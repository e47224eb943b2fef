// SPDX-License-Identifier: MIT
// Confinement by a rigid cylindrical wall whose radius is servo-controlled to hold the measured
// radial pressure at P (the rigid-wall method of LIGGGHTS and Yade users).
#pragma once

#include <granulartriax/confinement/ramp.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <numbers>
#include <string>

namespace granulartriax::confinement {

/// Parameters of servo_cylinder.
struct servo_cylinder_params {
  real pressure = 100e3;        ///< target P [Pa], > 0, reached through the ramp
  real gain = 1e-6;             ///< G [m/(s Pa)]: wall speed per pascal of pressure error, > 0
  real max_speed = 0.01;        ///< |dR/dt| never exceeds this [m/s], > 0
  linear_ramp ramp{0, 1};       ///< the target grows linearly from 0 to P
  std::size_t cylinder = 0;     ///< index of the controlled wall among the simulation's cylinders
  std::size_t top_platen = 1;   ///< the loaded height is the platen separation
  std::size_t bottom_platen = 0;
  /// The surface the pressure is meant for lies this far inside the wall [m], >= 0: pushing a
  /// membrane of particles of radius r_m onto a specimen, 2 r_m, so that the wall's force is
  /// divided by the specimen's area 2 pi (R - 2 r_m) h, not its own, and the specimen feels P.
  real surface_offset = 0;
};

/// Each step, before the contacts: the pressure the particles exerted on the wall in the last
/// step, p = sum of normal contact forces / (2 pi (R - surface_offset) h), h the platen separation
/// or the part of it between the wall's z_min and z_max (keep the wall off clamped rings), is compared
/// with the (ramped) target, and the wall's radial speed is set to
///   dR/dt = clamp(G (p - P_target), -v_max, v_max):
/// too much pressure opens the wall, too little closes it. The speed limit is a hard maximum. The
/// gain G sets how fast the error decays: with a packing of radial stiffness K [N/m], the error
/// relaxes at a rate about G K / (2 pi R h) [1/s]; keep that well below 1/dt and below the
/// packing's own elastic frequency, or the wall oscillates.
class servo_cylinder {
public:
  explicit servo_cylinder(servo_cylinder_params p) : m_p(p) {
    const std::string who = "granulartriax::servo_cylinder";
    if (!(p.pressure > 0) || !std::isfinite(p.pressure))
      throw config_error(who + ": pressure must be positive, got " + std::to_string(p.pressure) + " Pa");
    if (!(p.gain > 0) || !std::isfinite(p.gain))
      throw config_error(who + ": gain must be positive, got " + std::to_string(p.gain) + " m/(s Pa)");
    if (!(p.max_speed > 0) || !std::isfinite(p.max_speed))
      throw config_error(who + ": max_speed must be positive, got " + std::to_string(p.max_speed) + " m/s");
    if (!(p.surface_offset >= 0) || !std::isfinite(p.surface_offset))
      throw config_error(who + ": surface_offset must be >= 0, got " + std::to_string(p.surface_offset) + " m");
    p.ramp.validate(who);
  }

  template <class Sim>
  void install(Sim& sim) {
    if (m_p.cylinder >= sim.cylinders())
      throw config_error("granulartriax::servo_cylinder: cylinder " + std::to_string(m_p.cylinder) +
                         " does not exist (" + std::to_string(sim.cylinders()) + " cylinders)");
    if (sim.planes() <= std::max(m_p.top_platen, m_p.bottom_platen))
      throw config_error("granulartriax::servo_cylinder: top_platen/bottom_platen name planes the simulation does not have");
    auto shared = m_state;
    const servo_cylinder_params p = m_p;
    sim.add_force_hook([shared, p](Sim& x) { control(x, p, *shared); }, "confinement");
  }

  [[nodiscard]] real target_pressure() const { return m_p.pressure; }
  /// The pressure the wall measured in the last step [Pa].
  template <class Sim>
  [[nodiscard]] real applied_pressure(const Sim&) const { return m_state->measured; }
  /// The measured pressure as state [Pa]: a checkpoint keeps it (the first record after a
  /// restart reads it before the next step measures again).
  [[nodiscard]] real measured_pressure() const { return m_state->measured; }
  void set_measured_pressure(real p) { m_state->measured = p; }

  /// The wall's radial load on the particles it touches now (its normal contact forces) [N]: the
  /// confinement term of the membrane's force balance.
  template <class Sim>
  [[nodiscard]] real radial_inward_force(const Sim& sim) const { return sim.cylinder_load(m_p.cylinder).normal_force; }
  /// The pressure on a wall of radius R [m] over height h [m] from a total normal force [N].
  static real pressure_on(real normal_force, real radius, real height) {
    return normal_force / (2 * std::numbers::pi_v<real> * radius * height);
  }

private:
  struct state {
    real measured = 0;
  };

  template <class Sim>
  static void control(Sim& sim, const servo_cylinder_params& p, state& st) {
    auto& wall = sim.cylinder(p.cylinder);
    // The loaded height: the platen separation, or the part of it the wall covers.
    const real top = std::min(sim.plane(p.top_platen).point.z(), wall.z_max);
    const real bottom = std::max(sim.plane(p.bottom_platen).point.z(), wall.z_min);
    const real height = top - bottom;
    st.measured = pressure_on(sim.cylinder_load(p.cylinder).normal_force, wall.radius - p.surface_offset, height);
    const real target = p.ramp(sim.time()) * p.pressure;
    wall.radial_velocity = std::clamp(p.gain * (st.measured - target), -p.max_speed, p.max_speed);
  }

  servo_cylinder_params m_p;
  std::shared_ptr<state> m_state = std::make_shared<state>();
};

} // namespace granulartriax::confinement
