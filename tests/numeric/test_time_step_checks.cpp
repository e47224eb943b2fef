// SPDX-License-Identifier: MIT
// The time-step checks of simulation::prepare(): a readable refusal above max_time_step_fraction
// of the Rayleigh step, a warning above 0.3 of it that quotes how far off the restitution is,
// and integrate::restitution_error's small integration against the engine's own impact.
#include "impact.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace granulartriax;

namespace {

// Two of the paper's 3 mm glass beads meeting head-on at `speed`, the gap closed `phase` of a
// step's approach after the first drift.
struct pair_impact {
  material::material_table table;
  material::material_id glass;
  explicit pair_impact(double e) {
    glass = table.add({"glass", 70e9, 0.22, 2500});
    table.set_pair(glass, glass, {e, 0, 0});
  }
  simulation::simulation<> make(double dt, double speed = 1, double phase = 0.5) const {
    simulation::simulation<> sim(table, {.time_step = dt, .gravity = vec3::Zero(), .threads = 1});
    const double gap = speed * dt * phase;
    sim.add_particle({.position = vec3(0, 0, 1.5e-3 + gap / 2),
                      .radius = 1.5e-3,
                      .material = glass,
                      .velocity = vec3(0, 0, -speed / 2)});
    sim.add_particle({.position = vec3(0, 0, -1.5e-3 - gap / 2),
                      .radius = 1.5e-3,
                      .material = glass,
                      .velocity = vec3(0, 0, speed / 2)});
    return sim;
  }
};

const double glass_rayleigh = integrate::rayleigh_time_step(1.5e-3, 70e9, 0.22, 2500);

}  // namespace

TEST_CASE("time step: exactly max_time_step_fraction passes, and above it the refusal names the times in "
          "engineering notation",
          "[numeric][time_step]") {
  // verification.md: the 3 mm glass bead's Rayleigh step is 1.525 us.
  const pair_impact p(0.7);
  auto at_limit = p.make(0.5 * glass_rayleigh);
  CHECK_NOTHROW(at_limit.prepare());
  auto sim = p.make(0.6 * glass_rayleigh);
  try {
    sim.prepare();
    FAIL("no error");
  } catch (const config_error& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find(" ns is 0.6 of the Rayleigh step 1.525 µs of particle") != std::string::npos);
    CHECK(m.find("time_step 914.") != std::string::npos);  // 0.6 x 1.5246 µs
    CHECK(m.find("radius 1.5 mm") != std::string::npos);
    CHECK(m.find("above max_time_step_fraction = 0.5") != std::string::npos);
  }
}

TEST_CASE("time step: above 0.3 of the Rayleigh step a warning says how far off the restitution is",
          "[numeric][time_step]") {
  const pair_impact p(0.7);
  auto quiet = p.make(0.29 * glass_rayleigh);
  quiet.prepare();
  CHECK(quiet.warnings().empty());
  auto coarse = p.make(0.45 * glass_rayleigh);
  coarse.prepare();
  REQUIRE(coarse.warnings().size() == 1);
  const std::string w = coarse.warnings()[0];
  INFO(w);
  CHECK(w.find("is 0.45 of the Rayleigh step 1.525 µs") != std::string::npos);
  // The figure it quotes is restitution_error's for two of these beads (checked below against the
  // engine's own impact).
  const auto& c = p.table.constants(p.glass, p.glass);
  const double mass = 2500 * 4 * std::numbers::pi / 3 * std::pow(1.5e-3, 3);
  const double error =
      integrate::restitution_error(mass / 2, 0.75e-3, c.effective_youngs, 0.7, 0.45 * glass_rayleigh);
  CHECK(error > 0.005);  // about 1.5 % at 0.45 of the Rayleigh step for e = 0.7 (docs/contact-model.md)
  CHECK(w.find("'glass'-'glass' (input restitution 0.7) at 0.1-1 m/s rebounds up to " +
               significant(100 * error, 2) + " % off") != std::string::npos);
  // Preparing again does not repeat it.
  coarse.add_particle({.position = vec3(1, 0, 0), .radius = 1.5e-3, .material = p.glass});
  coarse.prepare();
  CHECK(coarse.warnings().size() == 1);
}

TEST_CASE("time step: integrate::integrated_restitution follows the engine's own head-on impact",
          "[numeric][time_step]") {
  // The small integration behind the warning against two beads in the simulation, at the same
  // dt and the same start phase; e = -v_out / v_in along the line of centres.
  const double mass = 2500 * 4 * std::numbers::pi / 3 * std::pow(1.5e-3, 3);
  for (double e : {0.5, 0.7}) {
    const pair_impact p(e);
    const auto& c = p.table.constants(p.glass, p.glass);
    for (double fraction : {0.1, 0.4}) {
      for (double phase : {0.0, 0.5, 0.75}) {
        DYNAMIC_SECTION("e " << e << ", dt " << fraction << " of Rayleigh, phase " << phase) {
          const double dt = fraction * glass_rayleigh;
          auto sim = p.make(dt, 1, phase);
          const auto m = test::run_impact(sim, true, 1e-3);
          const double engine = m.relative_normal_out / 1.0;
          const double small =
              integrate::integrated_restitution(mass / 2, 0.75e-3, c.effective_youngs, c.beta, 1, dt, phase);
          CHECK(small == Approx(engine).epsilon(1e-6));
        }
      }
    }
  }
  // And with dt -> 0 the input comes back (verification.md: the mapping beta(e) is exact for Hertz).
  const pair_impact glass(0.7);
  const auto& c = glass.table.constants(glass.glass, glass.glass);
  CHECK(integrate::integrated_restitution(mass / 2, 0.75e-3, c.effective_youngs, c.beta, 1,
                                          1e-3 * glass_rayleigh, 0.5) == Approx(0.7).epsilon(2e-4));
  CHECK(integrate::restitution_error(mass / 2, 0.75e-3, c.effective_youngs, 0.7, 0.45 * glass_rayleigh) >
        0.005);
}
