// SPDX-License-Identifier: MIT
// An oblique impact of the paper's 3 mm glass bead (Table 1) on a glass plane or on an equal bead,
// gravity off, and its rebound normalised as Chung & Ooi (2011, test 4) normalise it.
#pragma once

#include <granulartriax/granulartriax.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace granulartriax::test {

/// A simulation's policies with `Law` as the contact law.
template <class Law>
struct law_policies : simulation::default_policies {
  using contact_law = Law;
};

struct oblique_case {
  double incidence_deg = 45;    ///< angle of the relative velocity from the contact normal [deg]
  double restitution = 0.7;     ///< e [-]
  double friction = 0.5;        ///< mu_s [-]
  double rolling = 0.01;        ///< mu_r [-]
  double speed = 3.9;           ///< |relative velocity| [m/s]
  double youngs = 70e9;         ///< the glass's Young's modulus, Table 1's unless a test stiffens it [Pa]
  double step_fraction = 0.01;  ///< dt over the bead's Rayleigh step [-]
  double start_gap = 1e-7;      ///< surface gap at the start [m]
  bool on_bead = false;         ///< an equal bead, the two approaching symmetrically, instead of the plane
};

struct oblique_rebound {
  double theta1 = 0;  ///< 2 v_t,in / (mu (1 + e) v_n,in) [-]
  double theta2 = 0;  ///< 2 v_cp,out / (mu (1 + e) v_n,in): the contact point's tangential rebound [-]
  double omega = 0;   ///< the spin over its rigid-body gross-sliding value, times 5 (Chung & Ooi's Omega) [-]
  double tangential_restitution = 0;  ///< v_cp,out / v_cp,in, signed [-]
  double rebound_angle_deg = 0;       ///< of the relative velocity of the centres from the normal [deg]
  double normal_restitution = 0;      ///< -v_n,out / v_n,in [-]
  double time_step = 0;               ///< [s]
};

inline constexpr double glass_radius = 1.5e-3;  // [m], the paper's 3 mm beads

/// Runs one impact with the contact law `Law` (the default: the paper's) until the bodies part.
template <class Law = contact::hertz_mindlin_rolling>
oblique_rebound oblique_impact(const oblique_case& c) {
  const double radius = glass_radius;
  material::material_table table;
  const auto glass = table.add({"glass", c.youngs, 0.22, 2500});
  table.set_pair(glass, glass, {c.restitution, c.friction, c.rolling});
  const double rayleigh = integrate::rayleigh_time_step(radius, c.youngs, 0.22, 2500);
  const double dt = c.step_fraction * rayleigh;
  simulation::simulation<law_policies<Law>> sim(table,
                                                {.time_step = dt, .gravity = vec3::Zero(), .threads = 1});
  const double a = c.incidence_deg * std::numbers::pi / 180;
  const double vn = c.speed * std::cos(a), vt = c.speed * std::sin(a);
  if (c.on_bead) {
    const double h = radius + c.start_gap / 2;
    sim.add_particle({.position = vec3(0, 0, h),
                      .radius = radius,
                      .material = glass,
                      .velocity = vec3(vt / 2, 0, -vn / 2)});
    sim.add_particle({.position = vec3(0, 0, -h),
                      .radius = radius,
                      .material = glass,
                      .velocity = vec3(-vt / 2, 0, vn / 2)});
  } else {
    sim.add_particle({.position = vec3(0, 0, radius + c.start_gap),
                      .radius = radius,
                      .material = glass,
                      .velocity = vec3(vt, 0, -vn)});
    sim.add_plane({.name = "plane", .material = glass});
  }
  const auto& p = sim.particles();
  const double mass = 2500 * 4 * std::numbers::pi / 3 * radius * radius * radius * (c.on_bead ? 0.5 : 1);
  const double reduced = c.on_bead ? radius / 2 : radius;
  const double reach =
      c.start_gap / vn +
      20 * integrate::hertz_contact_time(mass, reduced, table.constants(glass, glass).effective_youngs, vn);
  const auto steps = static_cast<std::size_t>(reach / dt) + 100;
  bool touched = false;
  std::size_t s = 0;
  for (; s < steps; ++s) {
    sim.step();
    const bool touching = sim.pair_stats().contacts + sim.wall_stats().contacts > 0;
    if (touching)
      touched = true;
    else if (touched)
      break;
  }
  if (s == steps) throw std::runtime_error("oblique_impact: the bodies did not part");
  // Relative velocity of the centres and of the contact points, normal +z from body 1 (or the plane) to 0.
  vec3 v = p.velocity(0);
  double spin = p.angular_velocity(0).y();  // of body 0; the pair's spins are equal by symmetry
  double spin_sum = spin;
  double mass_ratio = 1;  // m* / m
  if (c.on_bead) {
    v -= p.velocity(1);
    spin_sum += p.angular_velocity(1).y();
    mass_ratio = 0.5;
  }
  const double vcp = v.x() - radius * spin_sum;
  const double scale = c.friction * (1 + c.restitution) * vn;
  // Gross sliding throughout: a tangential impulse mu (1 + e) m* v_n, so omega = that R / I.
  const double sliding_spin = c.friction * (1 + c.restitution) * mass_ratio * vn / (0.4 * radius);
  oblique_rebound r;
  r.theta1 = 2 * vt / scale;
  r.theta2 = 2 * vcp / scale;
  r.omega = 5 * spin / sliding_spin;
  r.tangential_restitution = vcp / vt;
  r.rebound_angle_deg = std::atan2(v.x(), v.z()) * 180 / std::numbers::pi;
  r.normal_restitution = v.z() / vn;
  r.time_step = dt;
  return r;
}

}  // namespace granulartriax::test
