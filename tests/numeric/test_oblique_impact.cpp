// SPDX-License-Identifier: MIT
// Oblique impact of an alumina sphere on a rigid plane, Chung & Ooi (2011) test 4 (Kharaz,
// Gorham & Salman 2001): normalised rebound values against the rigid-body limits of
// reference/verification.md, and the reversal of the contact-point velocity at small incidence
// that only a model with tangential compliance shows.
#include "impact.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;

namespace {

struct oblique_result {
  double theta1, theta2, omega;
};

oblique_result oblique(double incidence_deg) {
  const double radius = 0.0025, speed = 3.9, mu = 0.092, e = 0.98;
  material::material_table table;
  const auto m = table.add({"alumina", 3.8e11, 0.23, 4000});
  const auto rigid = table.add(test::rigid_material());
  table.set_pair(m, rigid, {e, mu, 0.0});
  simulation::simulation<> sim(table, {.time_step = 2e-9, .gravity = vec3::Zero()});
  const double a = incidence_deg * std::numbers::pi / 180;
  const double vn = speed * std::cos(a), vt = speed * std::sin(a);
  sim.add_particle(
      {.position = vec3(0, 0, radius + 1e-7), .radius = radius, .material = m, .velocity = vec3(vt, 0, -vn)});
  sim.add_plane({.name = "plane", .material = rigid});
  const auto r = test::run_impact(sim, false, 1e-4);
  const double scale = mu * (1 + e) * vn;
  // Contact point velocity: v + omega x (-R n) with n = +z, so v_x - R omega_y.
  const double vcp = r.velocity_out.x() - radius * r.angular_velocity_out.y();
  return {2 * vt / scale, 2 * vcp / scale, 2 * radius * r.angular_velocity_out.y() / scale};
}

}  // namespace

TEST_CASE("oblique impact: gross sliding on the rigid-body lines within 2%", "[numeric][oblique]") {
  for (double deg : {50.0, 60.0, 70.0, 80.0}) {
    DYNAMIC_SECTION("incidence " << deg << " deg") {
      const auto r = oblique(deg);
      INFO("Theta1 " << r.theta1 << " Theta2 " << r.theta2 << " Omega " << r.omega);
      REQUIRE(r.theta1 >= 7);
      CHECK(r.omega == Approx(5).epsilon(0.02));
      CHECK(r.theta2 == Approx(r.theta1 - 7).epsilon(0.02));
    }
  }
}

TEST_CASE("oblique impact: the contact point's tangential velocity reverses at small incidence",
          "[numeric][oblique]") {
  // Below Theta1 = 7 the contact sticks for part of the impact and the tangential spring throws
  // the contact point back (Theta2 < 0), which a model without tangential history cannot do.
  // (At Theta1 < ~1.5 the total-form Mindlin spring of eq. 2 completes a whole oscillation during
  // the impact and Theta2 returns close to Theta1; see docs/contact-model.md.)
  for (double deg : {12.0, 16.0, 20.0, 25.0}) {
    DYNAMIC_SECTION("incidence " << deg << " deg") {
      const auto r = oblique(deg);
      INFO("Theta1 " << r.theta1 << " Theta2 " << r.theta2 << " Omega " << r.omega);
      REQUIRE(r.theta1 < 7);
      CHECK(r.theta2 < 0);
      // Partial sticking: the spin lies between the sticking line (5/7) Theta1 and the sliding 5.
      CHECK(r.omega < 5);
      CHECK(r.omega > 5.0 / 7.0 * r.theta1 * 0.9);
    }
  }
}
