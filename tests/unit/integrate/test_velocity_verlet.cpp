// SPDX-License-Identifier: MIT
// Velocity Verlet: second order, and the rolling torque never reverses a spin.
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace granulartriax;

namespace {

/// A harmonic oscillator x'' = -w^2 x integrated to t = 1 with n steps; returns |x(1) - cos w|.
double oscillator_error(int n) {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  s.add({.position = vec3(1, 0, 0), .radius = 0.1}, t);
  const double w = 2.0, dt = 1.0 / n, m = s.mass(0);
  integrate::velocity_verlet vv;
  s.force.set(0, vec3(-w * w * m * s.position.x[0], 0, 0));
  for (int k = 0; k < n; ++k) {
    vv.kick(s, 0.5 * dt);
    vv.drift(s, dt);
    s.force.set(0, vec3(-w * w * m * s.position.x[0], 0, 0));
    vv.kick(s, 0.5 * dt);
  }
  return std::abs(s.position.x[0] - std::cos(w));
}

} // namespace

TEST_CASE("velocity verlet is second order", "[integrate]") {
  const double e1 = oscillator_error(100), e2 = oscillator_error(200), e4 = oscillator_error(400);
  CHECK(std::log2(e1 / e2) == Approx(2).margin(0.05));
  CHECK(std::log2(e2 / e4) == Approx(2).margin(0.05));
}

TEST_CASE("rolling torque slows a spin to zero and never reverses it", "[integrate][rolling]") {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  s.add({.radius = 0.001, .angular_velocity = vec3(0, 0, 1.0)}, t);
  integrate::velocity_verlet vv;
  // A torque that would remove 0.4 rad/s per half step.
  s.rolling_torque[0] = 0.4 / (0.5 * 1.0 * s.inv_inertia[0]);
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity.z[0] == Approx(0.6));
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity.z[0] == Approx(0.2));
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity.z[0] == 0.0);
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity(0).norm() == 0.0);
}

TEST_CASE("time step helpers: Rayleigh steps of the paper's materials", "[integrate]") {
  // verification.md: glass 3 mm 1.525 us, glass 5 mm 2.541 us, membrane r 0.5 mm 5.68 us.
  CHECK(integrate::rayleigh_time_step(0.0015, 70e9, 0.22, 2500) == Approx(1.525e-6).epsilon(2e-3));
  CHECK(integrate::rayleigh_time_step(0.0025, 70e9, 0.22, 2500) == Approx(2.541e-6).epsilon(2e-3));
  CHECK(integrate::rayleigh_time_step(0.0005, 0.25e9, 0.25, 1100) == Approx(5.68e-6).epsilon(2e-3));
  // Chung & Ooi test 1 glass pair: t_c = 40.34 us.
  CHECK(integrate::hertz_contact_time(5.864e-3, 0.005, 2.5e10, 20) == Approx(40.34e-6).epsilon(2e-3));
}
