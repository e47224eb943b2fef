// SPDX-License-Identifier: MIT
// Constant-torque rolling friction (paper eq. 5): a sphere rolling without slip on a plane
// decelerates at a = (5/7) mu_r g (torque about the contact point), so it stops after v0/a at a
// distance v0^2/(2a) (reference/verification.md, "Rolling friction").
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace granulartriax;

TEST_CASE("rolling friction: a rolling sphere stops in the predicted time and distance within 1%",
          "[numeric][rolling]") {
  const double radius = 0.0015, g = 9.81, v0 = 0.01;
  for (double mu_r : {0.05, 0.2}) {
    DYNAMIC_SECTION("mu_r = " << mu_r) {
      material::material_table table;
      const auto glass = table.add({"glass", 70e9, 0.22, 2500});
      table.set_pair(glass, glass, {0.7, 0.5, mu_r});
      simulation::simulation<> sim(table, {.time_step = 2e-7, .gravity = vec3(0, 0, -g)});
      // Start at the static Hertz overlap, m g = 4/3 E* sqrt(R) delta^(3/2), rolling along +x.
      const double mass = 2500 * 4.0 / 3.0 * 3.141592653589793 * std::pow(radius, 3);
      const double estar = 1 / (2 * (1 - 0.22 * 0.22) / 70e9);
      const double delta = std::pow(mass * g / (4.0 / 3.0 * estar * std::sqrt(radius)), 2.0 / 3.0);
      sim.add_particle({.position = vec3(0, 0, radius - delta),
                        .radius = radius,
                        .material = glass,
                        .velocity = vec3(v0, 0, 0),
                        .angular_velocity = vec3(0, v0 / radius, 0)});
      sim.add_plane({.name = "plane", .material = glass});
      const double a = 5.0 / 7.0 * mu_r * g;
      const double t_stop = v0 / a, x_stop = v0 * v0 / (2 * a);
      const auto& p = sim.particles();
      bool stopped = sim.run_until([](const auto& s) { return s.particles().angular_velocity.y[0] <= 0; },
                                   static_cast<std::size_t>(2 * t_stop / sim.time_step()));
      REQUIRE(stopped);
      CHECK(sim.time() == Approx(t_stop).epsilon(0.01));
      CHECK(p.position.x[0] == Approx(x_stop).epsilon(0.01));
      // The torque never reverses the spin: it stays at zero, it does not swing negative.
      sim.run(2000);
      CHECK(std::abs(p.angular_velocity.y[0]) < 1e-3 * v0 / radius);
    }
  }
}
