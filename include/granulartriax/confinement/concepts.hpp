// SPDX-License-Identifier: MIT
// The ConfinementPolicy role as a C++20 concept, and the specimen frame the protocol hands it.
#pragma once

#include <granulartriax/confinement/ramp.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granulartriax::confinement {

/// What the triaxial protocol knows of the specimen when the confine stage starts: everything a
/// confinement policy may set itself up from. SI units.
/// Which cylinder the confining pressure P acts on (docs/confinement.md, "Which surface carries P").
enum class pressure_surface : std::uint8_t {
  specimen,  ///< the specimen's surface, the membrane's inner side, R_c - r_m: P on the grains
  centres    ///< the membrane's centres, R_c: eq. 6 with the paper's literal r_s^init
};

struct confinement_frame {
  real pressure = 100e3;        ///< P [Pa], the confining pressure asked for
  linear_ramp ramp{0, 1};       ///< from the start of the confine stage over the ramp time [s]
  real membrane_radius = 0;     ///< R_c: the membrane particles' centres from the axis, as built [m]
  real particle_radius = 0;     ///< r_m: radius of the membrane particles [m]
  real initial_height = 0;      ///< h0: platen separation after consolidation [m]
  real ring_pitch = 0;          ///< axial distance between membrane rings [m]
  real axis_x = 0, axis_y = 0;  ///< the specimen axis [m]
  std::size_t bottom_platen = 0, top_platen = 1;  ///< indices among the simulation's planes
  material::material_id wall_material = 0;        ///< material of rigid walls (the loading plates')
  real wall_servo_gain = 4e-8;  ///< servo-controlled walls: speed per pascal of pressure error [m/(s Pa)]
  real wall_max_speed = 0.01;   ///< servo-controlled walls: speed limit [m/s]
  /// The membrane's triangles as store slots, area vectors pointing outwards (valid until the
  /// next re-sort: a policy that keeps them remaps them in a permute hook).
  const std::vector<std::array<index_t, 3>>* triangles = nullptr;
  pressure_surface surface = pressure_surface::specimen;  ///< the cylinder P acts on

  /// The radius of the cylinder P acts on [m]: R_c - r_m or R_c.
  [[nodiscard]] real loaded_radius() const noexcept {
    return surface == pressure_surface::centres ? membrane_radius : membrane_radius - particle_radius;
  }
};

/// Stands for any simulation type in ConfinementPolicy: the members that take a simulation are
/// templates over it, so the concept checks their form, and the protocol checks them again
/// against its own simulation (ConfinementPolicyFor).
struct any_simulation {};

/// ConfinementPolicy: how the triaxial protocol confines its specimen (paper §3.3). The protocol
/// holds one as a member (never copied once installed) and calls, for a simulation `sim`:
///  - `c.prepare(sim, frame)`: once, when the confine stage starts, before install(): adds what
///    the policy brings to the simulation itself (a servo-controlled wall adds the wall);
///  - `c.install(sim, frame)`: takes its parameters from the frame and registers its force and
///    permute hooks; after prepare(), and again on a simulation restored from a checkpoint. The
///    hooks may point at `c`: it must stay where it is while the simulation runs;
///  - `c.after_steps(sim)`: after every run of steps of the confine and shear loops (a wall
///    spanning the free membrane follows the platens);
///  - `C::follows_every_step` (bool): when true, the loops run one step at a time, so that
///    after_steps() sees every step;
///  - `cc.applied_pressure(csim)` -> real: the pressure applied now [Pa] (ramped, or measured,
///    as the policy defines it): the record's applied_pressure and the axial servo's target;
///  - `cc.holds_pressure(csim, tolerance)` -> bool: whether the policy holds P within the
///    relative `tolerance`; the confine stage waits for it (true for an imposed force);
///  - `cc.radial_inward_force(csim)` -> real: the sum of the inward radial components of the
///    forces it applies now to the free membrane particles [N], the confinement term of the
///    membrane's force balance;
///  - `cc.save(binary_writer&)` and `c.load(binary_reader&)`: its state in a checkpoint (one
///    real for the built-in policies: the servo's measured pressure, 0 for the others);
///  - `C::parameter_code` (int): what the checkpoint's parameter text records as `confinement`,
///    so that a checkpoint is resumed with its own policy only (0 radial_body_force,
///    1 follower_pressure, 2 servo_cylinder; a user's policy picks another number).
/// Conditional: a policy that loads the membrane's triangles provides `cc.triangles()`, its
/// copy kept right through re-sorts, which the checkpoint stores once it is installed.
/// Models: radial_body_force (the paper's eq. 6-8), follower_pressure (P on the membrane's own
/// triangulated surface), servo_cylinder (a rigid wall held at P).
template <class C, class Sim>
concept ConfinementPolicyFor = requires(C c, const C cc, Sim& sim, const Sim& csim,
                                        const confinement_frame& f, binary_writer& w, binary_reader& r,
                                        real tolerance) {
  c.prepare(sim, f);
  c.install(sim, f);
  c.after_steps(sim);
  { C::follows_every_step } -> std::convertible_to<bool>;
  { cc.applied_pressure(csim) } -> std::convertible_to<real>;
  { cc.holds_pressure(csim, tolerance) } -> std::convertible_to<bool>;
  { cc.radial_inward_force(csim) } -> std::convertible_to<real>;
  cc.save(w);
  c.load(r);
  { C::parameter_code } -> std::convertible_to<int>;
};

/// ConfinementPolicyFor any simulation (see any_simulation).
template <class C>
concept ConfinementPolicy = ConfinementPolicyFor<C, any_simulation>;

}  // namespace granulartriax::confinement
