// SPDX-License-Identifier: MIT
// Example 04: a contact law of your own. Two sub-models written against contact/concepts.hpp, a
// linear spring and a dashpot set by its damping ratio, composed with contact_model into a law;
// two spheres collide head on and the contact time and restitution are checked against the
// analytic linear spring-dashpot. Exit status 0 when both agree.
#include <granulartriax/granulartriax.hpp>

#include <cmath>
#include <cstdio>

using namespace granulartriax;

namespace {

/// Normal model: a linear spring, F_n = k delta [N], whatever the materials (a NormalModel).
struct linear_spring {
  static constexpr std::size_t history_size = 0;  // no per-contact history
  real stiffness = 1e5;                           ///< k [N/m]

  [[nodiscard]] contact::normal_state evaluate(const material::pair_constants&,
                                               const contact::contact_geometry& g) const {
    contact::normal_state s;
    s.elastic_force = stiffness * g.overlap;
    s.stiffness = stiffness;                             // dF_n / d delta
    s.contact_radius = std::sqrt(g.radius * g.overlap);  // for a tangential model, if one is used
    s.total_force = s.elastic_force;
    return s;
  }
};
static_assert(contact::NormalModel<linear_spring>);

/// Damping model: the dashpot eta = 2 zeta sqrt(S m*) [N s/m] of damping ratio zeta [-] for a
/// contact of stiffness S [N/m] between bodies of effective mass m* [kg] (a DampingModel).
struct damping_ratio {
  static constexpr std::size_t history_size = 0;
  real zeta = 0.2;  ///< [-], 0 <= zeta < 1

  [[nodiscard]] real coefficient(const material::pair_constants&, real stiffness, real mass) const {
    return 2 * zeta * std::sqrt(stiffness * mass);
  }
};
static_assert(contact::DampingModel<damping_ratio>);

/// The law: spring and dashpot along the normal, no friction, no rolling resistance. Its
/// sub-models have no lane form (evaluate_lanes, coefficient_lanes), so the kernels evaluate it
/// one contact at a time.
using spring_dashpot =
    contact::contact_model<linear_spring, damping_ratio, contact::no_tangential, contact::no_rolling>;
static_assert(contact::ContactLaw<spring_dashpot>);

struct spring_dashpot_policies : simulation::default_policies {
  using contact_law = spring_dashpot;
};

struct impact {
  double contact_time = 0;  ///< [s]
  double restitution = 0;   ///< [-]
};

/// Two equal glass spheres of radius `r` [m] approach at `speed` [m/s] in total; returns how long
/// the kernel saw them touch and the ratio of separation to approach speed.
impact collide(const spring_dashpot& law, double r, double speed, double dt) {
  material::material_table table;
  const auto glass = table.add({"glass", 70e9, 0.22, 2500});
  simulation::simulation<spring_dashpot_policies> sim(table, {.time_step = dt, .gravity = vec3::Zero()}, law);
  // 0.2 um apart: the contact begins after about ten steps.
  sim.add_particle({.position = vec3(-r - 1e-7, 0, 0),
                    .radius = r,
                    .material = glass,
                    .velocity = vec3(0.5 * speed, 0, 0)});
  sim.add_particle({.position = vec3(r + 1e-7, 0, 0),
                    .radius = r,
                    .material = glass,
                    .velocity = vec3(-0.5 * speed, 0, 0)});
  impact out;
  std::size_t touching = 0;
  for (int s = 0; s < 1000000; ++s) {
    sim.step();
    if (sim.pair_stats().contacts > 0)
      ++touching;
    else if (touching > 0)
      break;
  }
  const auto& p = sim.particles();
  out.contact_time = static_cast<double>(touching) * dt;
  out.restitution = (p.velocity.x[1] - p.velocity.x[0]) / speed;
  return out;
}

}  // namespace

int main() {
  const double pi = 3.141592653589793;
  const double r = 0.0015, density = 2500, speed = 1.0, dt = 1e-8;
  const spring_dashpot law{.normal = {.stiffness = 1e5}, .damping = {.zeta = 0.2}};

  // The analytic linear spring-dashpot: m* x'' + eta x' + k x = 0 from x = 0, x' = speed, until
  // x = 0 again (the force may turn tensile before, as it does in the law).
  const double m = density * 4.0 / 3.0 * pi * r * r * r, mstar = m / 2;
  const double k = law.normal.stiffness, zeta = law.damping.zeta;
  const double omega0 = std::sqrt(k / mstar);
  const double contact_time = pi / (omega0 * std::sqrt(1 - zeta * zeta));
  const double restitution = std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta));

  const impact got = collide(law, r, speed, dt);
  std::printf("Two 3 mm glass beads, head on at %.2f m/s; linear spring k = %.3g N/m, damping ratio %.2f\n\n",
              speed, k, zeta);
  std::printf("%-18s %14s %14s %10s\n", "", "measured", "analytic", "error");
  std::printf("%-18s %14.6g %14.6g %9.2e\n", "contact time [s]", got.contact_time, contact_time,
              got.contact_time / contact_time - 1);
  std::printf("%-18s %14.6f %14.6f %9.2e\n", "restitution [-]", got.restitution, restitution,
              got.restitution - restitution);

  // The kernel sees the contact at whole steps, so the measured time lies within a step of the
  // analytic one at either end; velocity Verlet's own error at omega0 dt = 7.5e-4 is far below.
  // The restitution: the dashpot acts on the half-step velocity, a relative error on e of order
  // zeta omega0 dt = 1.5e-4 at most.
  const bool time_ok = std::abs(got.contact_time - contact_time) <= 2 * dt;
  const bool restitution_ok = std::abs(got.restitution - restitution) <= 2e-4;
  std::printf("\n%s\n", time_ok && restitution_ok ? "PASS" : "FAIL");
  return time_ok && restitution_ok ? 0 : 1;
}
