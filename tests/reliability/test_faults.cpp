// SPDX-License-Identifier: MIT
// Numerical faults are caught at the step they happen, naming the particle and the step: a NaN,
// an overlap beyond max_overlap, a particle leaving the domain, a velocity that exploded.
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace granulartriax;

namespace {

const material::paper_materials& mats() {
  static const material::paper_materials m = material::paper_table_1(0.01);
  return m;
}

/// Two beads falling freely (no contact until step `until`), particle ids 7 and 8.
simulation::simulation<> pair_of_beads(simulation::simulation_params p) {
  p.time_step = 2e-6;
  simulation::simulation<> sim(mats().table, p);
  sim.add_particle({.id = 7, .position = vec3(0, 0, 0), .radius = 1e-3, .material = mats().glass});
  sim.add_particle({.id = 8, .position = vec3(0.01, 0, 0), .radius = 1e-3, .material = mats().glass});
  return sim;
}

}  // namespace

TEST_CASE("faults: a NaN in the state stops the run at that step, naming the particle", "[faults]") {
  auto sim = pair_of_beads({});
  sim.add_force_hook([](simulation::simulation<>& s) {
    if (s.step_count() == 41)
      s.particles().force.y[1] = std::numeric_limits<real>::quiet_NaN();  // during step 42
  });
  REQUIRE_THROWS_WITH(sim.run(100),
                      Catch::Contains("at step 42 particle 8 has a non-finite position or velocity"));
  REQUIRE(sim.step_count() == 42);
}

TEST_CASE("faults: an overlap beyond max_overlap stops the run naming both particles", "[faults]") {
  simulation::simulation_params p;
  p.gravity = vec3::Zero();
  auto sim = pair_of_beads(p);
  // Head-on at 80 m/s: Hertz lets the soft beads overlap by about 0.45 of their radius.
  sim.particles().velocity.set(0, vec3(40, 0, 0));
  sim.particles().velocity.set(1, vec3(-40, 0, 0));
  std::string message;
  try {
    sim.run(2000);
  } catch (const instability_error& e) {
    message = e.what();
  }
  REQUIRE_THAT(message, Catch::Contains("particle 7 and particle 8 overlap by") &&
                            Catch::Contains("above max_overlap = 0.2"));
  // Contact begins when the gap of 8 mm closes at 80 m/s, at step 50; the overlap grows by
  // up to 160 µm a step and passes 200 µm within a few steps.
  REQUIRE(sim.step_count() > 50);
  REQUIRE(sim.step_count() < 60);
}

TEST_CASE("faults: a particle leaving the domain stops the run at the step it crosses", "[faults]") {
  simulation::simulation_params p;
  p.gravity = vec3(0, 0, -9.81);
  p.domain_min = vec3(-1, -1, -0.001);  // the beads fall through z = -1 mm after t = sqrt(2 h / g)
  p.domain_max = vec3(1, 1, 1);
  auto sim = pair_of_beads(p);
  REQUIRE_THROWS_WITH(sim.run(100000), Catch::Contains("particle 7 left the domain"));
  // z(t) = -g t^2 / 2 with velocity Verlet (exact for constant g): -1 mm at t = 14.278 ms.
  const real t_cross = std::sqrt(2 * 0.001 / 9.81);
  REQUIRE(sim.time() == Approx(t_cross).margin(2 * sim.time_step()));
}

TEST_CASE("faults: a velocity beyond max_speed stops the run: the velocities exploded", "[faults]") {
  simulation::simulation_params p;
  p.gravity = vec3(0, 0, -1000);  // 1000 m/s^2: 5 m/s after 5 ms = 2,500 steps
  p.max_speed = 5.001;
  auto sim = pair_of_beads(p);
  REQUIRE_THROWS_WITH(sim.run(100000), Catch::Contains("particle 7 moves at 5.002") &&
                                           Catch::Contains("above max_speed = 5.001"));
  REQUIRE(sim.step_count() == 2501);  // the first step whose speed exceeds 5.001 m/s (v = g n dt)
}

TEST_CASE("faults: bad limits are refused when the simulation is made", "[faults]") {
  simulation::simulation_params p;
  p.time_step = 1e-6;
  p.max_speed = 0;
  REQUIRE_THROWS_WITH(simulation::simulation<>(mats().table, p),
                      Catch::Contains("max_speed must be positive"));
  p.max_speed = 1;
  p.domain_min = vec3(0, 0, 0);
  p.domain_max = vec3(1, 1, 0);
  REQUIRE_THROWS_WITH(simulation::simulation<>(mats().table, p),
                      Catch::Contains("domain_min must lie below domain_max"));
}
