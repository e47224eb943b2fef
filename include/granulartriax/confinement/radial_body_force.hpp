// SPDX-License-Identifier: MIT
// The paper's confinement: a position-dependent body force on the membrane particles, directed
// horizontally towards the specimen axis (triaxial-segregated-dem.tex §3.3, eq. 6-8).
#pragma once

#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/confinement/imposed_force.hpp>
#include <granulartriax/confinement/ramp.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

namespace granulartriax::confinement {

/// Parameters of radial_body_force.
struct radial_body_force_params {
  real pressure = 100e3;    ///< P_c [Pa], > 0
  real initial_radius = 0;  ///< r_s^init: radius of the membrane cylinder at the start [m]
  real initial_height = 0;  ///< h_s^init: specimen (platen to platen) height at the start [m]
  /// Radius of the surface the pressure acts on, the specimen's (the membrane's inner surface,
  /// initial_radius - r_m) [m]; 0: initial_radius. F_c = P 2 pi loaded_radius h0, so that the
  /// contact pressure on an undeformed specimen is P; eq. 8's ratio r_t / r0 keeps using the
  /// centres (initial_radius). With the paper's literal r0 = centre radius, the pressure on the
  /// specimen's surface is P (R + r_m) / R: 2.6 % high for its 38 mm specimen.
  real loaded_radius = 0;
  linear_ramp ramp{0, 1};         ///< the force grows linearly over ramp.duration [s] (1 s in the paper)
  real axis_x = 0, axis_y = 0;    ///< the specimen axis [m]
  std::size_t top_platen = 1;     ///< index of the top platen among the simulation's planes
  std::size_t bottom_platen = 0;  ///< index of the bottom platen
};

/// F_c = P 2 pi r0 h0 (eq. 6) shared among the N_p membrane particles, F_init = F_c / N_p
/// (eq. 7), and at time t (eq. 8)
///   F = ramp(t) (h0 - dh)/h0 (r_t/r0) F_init,
/// horizontal, towards the axis: r_t is the particle's current distance from the axis, h0 - dh the
/// current platen separation. The force grows with r_t because a bulged particle stands for a
/// larger piece of an imaginary cylinder, and shrinks with the height because the membrane
/// shortens. The paper states the model's limits: it assumes axisymmetric deformation
/// (non-rotatable platens) and a radial area vector, so large lateral bulging over-confines.
/// N_p counts every membrane particle, the clamped end rings included, as the paper defines it;
/// the rings get no force (the platens hold them). So each free particle carries the pressure
/// on its own share of the cylinder, P (2 pi r0 h0) / N_p, and the local pressure on the
/// specimen is P up to a ring pitch in h0 (0.2 % for the paper's 80 mm; with the free particles
/// alone as N_p it would be h0 / (h0 - 2 r_m - pitch) P, 2.4 % high). The forces then add up to
/// F_c (N_p - N_rings) / N_p; without clamped particles, to F_c.
class radial_body_force : public imposed_force {
public:
  /// Unset: the protocol sets it up with install(sim, frame).
  radial_body_force() = default;
  explicit radial_body_force(radial_body_force_params p) : m_p(p) { validate(m_p); }

  static constexpr int parameter_code = 0;

  /// The paper's set-up from the specimen: r0 the membrane's centres, F_c on the frame's loaded
  /// surface (the specimen's, R_c - r_m, or the paper's literal r_s^init = R_c), h0 after
  /// consolidation; then install(sim).
  template <class Sim>
  void install(Sim& sim, const confinement_frame& f) {
    m_p = {.pressure = f.pressure,
           .initial_radius = f.membrane_radius,
           .initial_height = f.initial_height,
           .loaded_radius = f.loaded_radius(),
           .ramp = f.ramp,
           .axis_x = f.axis_x,
           .axis_y = f.axis_y,
           .top_platen = f.top_platen,
           .bottom_platen = f.bottom_platen};
    validate(m_p);
    install(sim);
  }

  /// Counts the membrane particles (N_p) and registers the body force as a force hook.
  template <class Sim>
  void install(Sim& sim) {
    const auto& s = sim.particles();
    std::size_t n = 0, free = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      n += (s.groups[i] & storage::group_membrane) ? 1 : 0;
      free += is_loaded(s.groups[i]) ? 1 : 0;
    }
    if (free == 0)
      throw config_error(
          "granulartriax::radial_body_force: the simulation has no free membrane particle to load");
    if (sim.planes() <= std::max(m_p.top_platen, m_p.bottom_platen))
      throw config_error("granulartriax::radial_body_force: top_platen/bottom_platen name planes the "
                         "simulation does not have");
    m_state.loaded = n;
    m_state.initial_force = total_force() / static_cast<real>(n);
    // The hook reads this object: it must stay where it is while the simulation runs.
    sim.add_force_hook([this](Sim& x) { apply(x, m_p, m_state); }, "confinement");
  }

  /// F_c = P 2 pi r0 h0 [N] (eq. 6), r0 = loaded_radius when given.
  [[nodiscard]] real total_force() const {
    const real r = m_p.loaded_radius > 0 ? m_p.loaded_radius : m_p.initial_radius;
    return m_p.pressure * 2 * std::numbers::pi_v<real> * r * m_p.initial_height;
  }
  /// F_init = F_c / N_p [N] (eq. 7); valid after install().
  [[nodiscard]] real initial_particle_force() const { return m_state.initial_force; }
  /// N_p: the membrane particles counted in eq. 7, clamped rings included; valid after install().
  [[nodiscard]] std::size_t loaded_particles() const { return m_state.loaded; }
  [[nodiscard]] real target_pressure() const { return m_p.pressure; }
  /// The nominal pressure applied now, ramp(t) P [Pa].
  template <class Sim>
  [[nodiscard]] real applied_pressure(const Sim& sim) const {
    return m_p.ramp(sim.time()) * m_p.pressure;
  }

  /// The sum of the inward radial components of the forces it applies now [N], eq. 8 summed over
  /// the loaded (free) membrane particles: the confinement term of the membrane's force balance.
  template <class Sim>
  [[nodiscard]] real radial_inward_force(const Sim& sim) const {
    const real height = sim.plane(m_p.top_platen).point.z() - sim.plane(m_p.bottom_platen).point.z();
    const real scale =
        m_p.ramp(sim.time()) * (height / m_p.initial_height) * m_state.initial_force / m_p.initial_radius;
    const auto& s = sim.particles();
    real sum = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (is_loaded(s.groups[i]))
        sum += scale * std::hypot(s.position.x[i] - m_p.axis_x, s.position.y[i] - m_p.axis_y);
    return sum;
  }

private:
  static void validate(const radial_body_force_params& p) {
    const std::string who = "granulartriax::radial_body_force";
    if (!(p.pressure > 0) || !std::isfinite(p.pressure))
      throw config_error(who + ": pressure must be positive, got " + std::to_string(p.pressure) + " Pa");
    if (!(p.initial_radius > 0))
      throw config_error(who + ": initial_radius must be positive, got " + std::to_string(p.initial_radius) +
                         " m");
    if (!(p.loaded_radius >= 0) || !(p.loaded_radius <= p.initial_radius))
      throw config_error(who + ": loaded_radius must lie in [0, initial_radius], got " +
                         std::to_string(p.loaded_radius) + " m");
    if (!(p.initial_height > 0))
      throw config_error(who + ": initial_height must be positive, got " + std::to_string(p.initial_height) +
                         " m");
    p.ramp.validate(who);
  }

  struct state {
    std::size_t loaded = 0;
    real initial_force = 0;
  };

  static bool is_loaded(std::uint32_t g) {
    return (g & storage::group_membrane) && !(g & storage::group_fixed);
  }

  template <class Sim>
  static void apply(Sim& sim, const radial_body_force_params& p, const state& st) {
    const real ramp = p.ramp(sim.time());
    if (ramp == 0) return;
    const real height = sim.plane(p.top_platen).point.z() - sim.plane(p.bottom_platen).point.z();
    // F / r_t = ramp (h/h0) F_init / r0: the radial unit vector times r_t is just (x, y).
    const real scale = ramp * (height / p.initial_height) * st.initial_force / p.initial_radius;
    auto& s = sim.particles();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!is_loaded(s.groups[i])) continue;
      s.force.x[i] -= scale * (s.position.x[i] - p.axis_x);
      s.force.y[i] -= scale * (s.position.y[i] - p.axis_y);
    }
  }

  radial_body_force_params m_p;
  state m_state;
};

static_assert(ConfinementPolicy<radial_body_force>);

}  // namespace granulartriax::confinement
