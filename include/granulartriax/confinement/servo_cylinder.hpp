// SPDX-License-Identifier: MIT
// Confinement by a rigid cylindrical wall whose radius is servo-controlled to hold the measured
// radial pressure at P (the rigid-wall method of LIGGGHTS and Yade users).
#pragma once

#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/confinement/ramp.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/geometry/walls.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

namespace granulartriax::confinement {

/// Parameters of servo_cylinder.
struct servo_cylinder_params {
  real pressure = 100e3;       ///< target P [Pa], > 0, reached through the ramp
  real gain = 1e-6;            ///< G [m/(s Pa)]: wall speed per pascal of pressure error, > 0
  real max_speed = 0.01;       ///< |dR/dt| never exceeds this [m/s], > 0
  linear_ramp ramp{0, 1};      ///< the target grows linearly from 0 to P
  std::size_t cylinder = 0;    ///< index of the controlled wall among the simulation's cylinders
  std::size_t top_platen = 1;  ///< the loaded height is the platen separation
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
  /// Unset: the protocol sets it up with prepare(sim, frame) and install(sim, frame).
  servo_cylinder() = default;
  explicit servo_cylinder(servo_cylinder_params p) : m_p(p) { validate(m_p); }

  /// The wall's span follows the platens after every step.
  static constexpr bool follows_every_step = true;
  static constexpr int parameter_code = 2;

  /// Adds the wall around the membrane's outer side (radius R_c + r_m), spanning the free rings
  /// (after_steps()).
  template <class Sim>
  void prepare(Sim& sim, const confinement_frame& f) {
    sim.add_cylinder({.name = "servo_wall",
                      .centre_x = f.axis_x,
                      .centre_y = f.axis_y,
                      .radius = f.membrane_radius + f.particle_radius,
                      .material = f.wall_material});
    span_free_rings(sim, f);
  }
  /// Controls the simulation's last cylinder (the wall prepare() added) with the frame's gain and
  /// speed limit, dividing by the specimen's surface, 2 r_m inside the wall; then install(sim).
  template <class Sim>
  void install(Sim& sim, const confinement_frame& f) {
    m_p = {.pressure = f.pressure,
           .gain = f.wall_servo_gain,
           .max_speed = f.wall_max_speed,
           .ramp = f.ramp,
           .cylinder = sim.cylinders() - 1,
           .top_platen = f.top_platen,
           .bottom_platen = f.bottom_platen,
           // The wall at R_c + r_m: 2 r_m outside the specimen's surface, r_m outside the centres.
           .surface_offset =
               f.surface == pressure_surface::centres ? f.particle_radius : 2 * f.particle_radius};
    validate(m_p);
    m_edge = f.particle_radius + 0.5 * f.ring_pitch;
    install(sim);
  }
  /// The wall spans the free membrane rings: from half a pitch above the bottom ring to half a
  /// pitch below the top one, which moves with the top platen.
  template <class Sim>
  void after_steps(Sim& sim) {
    auto& w = sim.cylinder(m_p.cylinder);
    w.z_min = sim.plane(m_p.bottom_platen).point.z() + m_edge;
    w.z_max = sim.plane(m_p.top_platen).point.z() - m_edge;
  }
  /// Whether the measured pressure lies within `tolerance` P of P.
  template <class Sim>
  [[nodiscard]] bool holds_pressure(const Sim&, real tolerance) const {
    return std::abs(m_measured - m_p.pressure) <= tolerance * m_p.pressure;
  }
  /// The measured pressure [Pa]: the first record after a restart reads it before the next step
  /// measures again.
  void save(binary_writer& w) const { w.put<real>(m_measured); }
  void load(binary_reader& r) { m_measured = r.get<real>("servo pressure"); }

  template <class Sim>
  void install(Sim& sim) {
    if (m_p.cylinder >= sim.cylinders())
      throw config_error("granulartriax::servo_cylinder: cylinder " + std::to_string(m_p.cylinder) +
                         " does not exist (" + std::to_string(sim.cylinders()) + " cylinders)");
    if (sim.planes() <= std::max(m_p.top_platen, m_p.bottom_platen))
      throw config_error(
          "granulartriax::servo_cylinder: top_platen/bottom_platen name planes the simulation does not have");
    // The hook reads and writes this object: it must stay where it is while the simulation runs.
    sim.add_force_hook([this](Sim& x) { m_measured = control(x, m_p); }, "confinement");
  }

  [[nodiscard]] real target_pressure() const { return m_p.pressure; }
  /// The pressure the wall measured in the last step [Pa].
  template <class Sim>
  [[nodiscard]] real applied_pressure(const Sim&) const {
    return m_measured;
  }
  [[nodiscard]] real measured_pressure() const { return m_measured; }

  /// The wall's radial load on the particles it touches now (its normal contact forces) [N]: the
  /// confinement term of the membrane's force balance.
  template <class Sim>
  [[nodiscard]] real radial_inward_force(const Sim& sim) const {
    return sim.cylinder_load(m_p.cylinder).normal_force;
  }
  /// The pressure on a wall of radius R [m] over height h [m] from a total normal force [N].
  static real pressure_on(real normal_force, real radius, real height) {
    return normal_force / (2 * std::numbers::pi_v<real> * radius * height);
  }

private:
  static void validate(const servo_cylinder_params& p) {
    const std::string who = "granulartriax::servo_cylinder";
    if (!(p.pressure > 0) || !std::isfinite(p.pressure))
      throw config_error(who + ": pressure must be positive, got " + std::to_string(p.pressure) + " Pa");
    if (!(p.gain > 0) || !std::isfinite(p.gain))
      throw config_error(who + ": gain must be positive, got " + std::to_string(p.gain) + " m/(s Pa)");
    if (!(p.max_speed > 0) || !std::isfinite(p.max_speed))
      throw config_error(who + ": max_speed must be positive, got " + std::to_string(p.max_speed) + " m/s");
    if (!(p.surface_offset >= 0) || !std::isfinite(p.surface_offset))
      throw config_error(who + ": surface_offset must be >= 0, got " + std::to_string(p.surface_offset) +
                         " m");
    p.ramp.validate(who);
  }

  /// The wall span of after_steps() before install() (the frame's platens).
  template <class Sim>
  void span_free_rings(Sim& sim, const confinement_frame& f) {
    auto& w = sim.cylinder(sim.cylinders() - 1);
    const real edge = f.particle_radius + 0.5 * f.ring_pitch;
    w.z_min = sim.plane(f.bottom_platen).point.z() + edge;
    w.z_max = sim.plane(f.top_platen).point.z() - edge;
  }

  /// Sets the wall's speed from the pressure it measured; returns that pressure [Pa].
  template <class Sim>
  static real control(Sim& sim, const servo_cylinder_params& p) {
    auto& wall = sim.cylinder(p.cylinder);
    // The loaded height: the platen separation, or the part of it the wall covers.
    const real top = std::min(sim.plane(p.top_platen).point.z(), wall.z_max);
    const real bottom = std::max(sim.plane(p.bottom_platen).point.z(), wall.z_min);
    const real height = top - bottom;
    const real measured =
        pressure_on(sim.cylinder_load(p.cylinder).normal_force, wall.radius - p.surface_offset, height);
    const real target = p.ramp(sim.time()) * p.pressure;
    wall.radial_velocity = std::clamp(p.gain * (measured - target), -p.max_speed, p.max_speed);
    return measured;
  }

  servo_cylinder_params m_p;
  real m_measured = 0;  ///< the pressure the wall measured in the last step [Pa]
  real m_edge = 0;      ///< the wall's ends from the platens: r_m + half a ring pitch [m]
};

static_assert(ConfinementPolicy<servo_cylinder>);

}  // namespace granulartriax::confinement
