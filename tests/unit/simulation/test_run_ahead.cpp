// SPDX-License-Identifier: MIT
// simulation<>::run() and run_until(): the next step's drift done in the step before, and the
// bound on the particles' moves, against step() in a loop. Compiled twice: as the other unit
// tests, and as the main job (-O3 -march=native, multiply-adds fused), where a particle's bits
// depend on whether the kick takes it in a lane group or in the rest.
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "fixtures.hpp"

using namespace granulartriax;
using Catch::Matchers::Contains;
using granulartriax::test::mixed_column;

namespace {

/// Whether two simulations stand in bitwise the same state: every particle's id, position,
/// velocities, force and torques, the walls' loads, the contact count, time and step.
std::size_t state_differences(const simulation::simulation<>& a, const simulation::simulation<>& b) {
  const auto& s = a.particles();
  const auto& t = b.particles();
  if (s.size() != t.size()) return 1 + std::max(s.size(), t.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    differ += s.id[i] != t.id[i] || s.position(i) != t.position(i) || s.velocity(i) != t.velocity(i) ||
              s.angular_velocity(i) != t.angular_velocity(i) || s.force(i) != t.force(i) ||
              s.torque(i) != t.torque(i) || s.rolling_torque[i] != t.rolling_torque[i];
  for (std::size_t w = 0; w < a.planes(); ++w)
    differ += a.plane_load(w).force != b.plane_load(w).force || a.plane(w).point != b.plane(w).point;
  for (std::size_t w = 0; w < a.cylinders(); ++w)
    differ +=
        a.cylinder_load(w).force != b.cylinder_load(w).force || a.cylinder(w).radius != b.cylinder(w).radius;
  differ += a.pair_stats().contacts != b.pair_stats().contacts || a.time() != b.time() ||
            a.step_count() != b.step_count() || a.neighbours().rebuilds() != b.neighbours().rebuilds();
  return differ;
}

/// Two size classes thrown about (rebuilds and re-sorts every few steps), a rising floor, a
/// shrinking mould, and 20 particles of fixed velocity: what run() must reproduce.
simulation::simulation<> busy_column(int threads) {
  auto sim = mixed_column(300, threads, 2, 0.5);
  auto& s = sim.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.velocity.z[i] -= 4;
    if (i % 37 == 5) {
      s.groups[i] |= storage::group_fixed;
      s.velocity.z[i] = 0.2;
    }
  }
  sim.plane(0).velocity = vec3(0, 0, 0.05);
  sim.cylinder(0).radial_velocity = -0.02;
  return sim;
}

}  // namespace

TEST_CASE("simulation: run() and run_until() give the bits of step() in a loop, on 1 to 3 threads",
          "[simulation][threads]") {
  // Inside run(), a step gives each particle the next step's half kick and drift as it finishes
  // it, and the next step skips its drift pass. The oracle: the same steps one step() at a time,
  // which never does that. With rebuilds and re-sorts, moving walls, fixed particles, a force
  // hook that reads positions, and an observer every 7 steps (the step it looks at is not
  // drifted ahead).
  for (int threads : {1, 2, 3}) {
    for (const bool hooked : {false, true}) {
      DYNAMIC_SECTION(threads << " thread(s), "
                              << (hooked ? "a force hook and an observer" : "nothing else")) {
        auto by_run = busy_column(threads), by_step = busy_column(threads);
        std::vector<real> seen_by_run, seen_by_step;
        if (hooked)
          for (auto* sim : {&by_run, &by_step}) {
            // A spring towards the axis, from the positions: 50 N/m per kg.
            sim->add_force_hook([](auto& self) {
              auto& s = self.particles();
              for (std::size_t i = 0; i < s.size(); ++i) {
                s.force.x[i] -= 50 * s.mass(i) * s.position.x[i];
                s.force.y[i] -= 50 * s.mass(i) * s.position.y[i];
              }
            });
            auto& seen = sim == &by_run ? seen_by_run : seen_by_step;
            sim->add_observer(7, [&seen](const auto& self) {
              real sum = 0;
              const auto& s = self.particles();
              for (std::size_t i = 0; i < s.size(); ++i)
                sum += s.position.z[i] + s.velocity.z[i] + s.force.z[i];
              seen.push_back(sum);
            });
          }
        by_run.run(3000);
        for (int k = 0; k < 3000; ++k) by_step.step();
        REQUIRE(by_run.neighbours().rebuilds() > 10);
        CHECK(state_differences(by_run, by_step) == 0);
        CHECK(seen_by_run == seen_by_step);
        // Step 1 drifts itself; with the observer, so does each step after one it looked at.
        const std::size_t ahead = hooked ? 2999 - 2999 / 7 : 2999;
        CHECK(by_run.profile().drifted_ahead == ahead);
        CHECK(by_step.profile().drifted_ahead == 0);

        // run_until(), stopping at a check: every 5th step is not drifted ahead, and the
        // condition sees the state step() leaves.
        const std::size_t stop_at = by_run.step_count() + 400;
        std::size_t checks = 0;
        const auto stop = [&](const auto& self) {
          ++checks;
          return self.step_count() >= stop_at;
        };
        CHECK(by_run.run_until(stop, 1000, 5));
        while (by_step.step_count() < stop_at) by_step.step();
        CHECK(checks == 80);
        CHECK(state_differences(by_run, by_step) == 0);
        CHECK(seen_by_run == seen_by_step);
        // After run(1), nothing is left drifted ahead: step() goes on from the same state.
        by_run.run(1);
        by_step.step();
        by_run.step();
        by_step.step();
        CHECK(state_differences(by_run, by_step) == 0);
      }
    }
  }
}

namespace {

/// The message of the instability_error that `steps` steps end with, by run() or by step() in a
/// loop, or "no fault".
std::string fault_message(simulation::simulation<>& sim, bool by_run, int steps) {
  try {
    if (by_run) sim.run(static_cast<std::size_t>(steps));
    for (int k = 0; !by_run && k < steps; ++k) sim.step();
  } catch (const instability_error& e) {
    return e.what();
  }
  return "no fault";
}

}  // namespace

TEST_CASE("simulation: a fault inside run() stops it at the step and particle that step() names",
          "[simulation][errors][threads]") {
  // A NaN velocity set by a force hook at step 90, and a particle thrown out of the domain: run()
  // must name the same step and particle as step() does, however far the others drifted ahead.
  for (int threads : {1, 2}) {
    DYNAMIC_SECTION(threads << " thread(s)") {
      const auto nan_message = [&](bool by_run) {
        auto sim = busy_column(threads);
        sim.add_force_hook([](auto& self) {
          if (self.step_count() == 89)
            self.particles().velocity.y[123] = std::numeric_limits<real>::quiet_NaN();
        });
        return fault_message(sim, by_run, 200);
      };
      const std::string nan_by_step = nan_message(false);
      CHECK_THAT(nan_by_step, Contains("step 90") && Contains("non-finite"));
      CHECK(nan_message(true) == nan_by_step);

      const auto out_message = [&](bool by_run) {
        // The top bead of a column leaves at 3 m/s through a lid 1 mm above it.
        const auto beads = triaxial::fill_cylinder({.count = 300,
                                                    .radius = 0.0015,
                                                    .cylinder_radius = 0.01,
                                                    .spacing = 1.05,
                                                    .jitter = 0.01,
                                                    .speed = 0.05,
                                                    .seed = 3,
                                                    .material = 0});
        std::size_t top = 0;
        for (std::size_t i = 0; i < beads.size(); ++i)
          if (beads[i].position.z() > beads[top].position.z()) top = i;
        auto p = material::paper_table_1();
        simulation::simulation<> sim(p.table, {.time_step = 4e-7,
                                               .threads = threads,
                                               .domain_max = vec3(1, 1, beads[top].position.z() + 1e-3)});
        for (auto x : beads) {
          x.material = p.glass;
          sim.add_particle(x);
        }
        sim.add_plane({.name = "floor", .material = p.loading_plate});
        sim.add_cylinder({.name = "mould", .radius = 0.01, .material = p.glass});
        sim.particles().velocity.z[top] = 3;
        return fault_message(sim, by_run, 5000);
      };
      const std::string out_by_step = out_message(false);
      CHECK_THAT(out_by_step, Contains("left the domain"));
      CHECK(out_message(true) == out_by_step);
    }
  }
}

TEST_CASE("simulation: inside run(), the bound on the particles' moves never hides a rebuild",
          "[simulation][neighbours]") {
  // Inside run() a step knows from the largest speed that no particle can have moved skin/2
  // since the list was built, until the sum of dt max |v| comes near skin/2; then the build
  // positions decide again. With a skin of a few micrometres, particles at 1 m/s cross skin/2
  // every few steps, so every case of that (the bound, the build positions in the forces pass,
  // and the whole store when the bound gave out in the middle of a step) decides rebuilds all
  // the time, and a wrong answer changes the bits. Oracle: step() in a loop, which always reads
  // the build positions.
  for (const real skin : {3e-6, 3e-5}) {
    for (int threads : {1, 2}) {
      DYNAMIC_SECTION("skin " << skin << " m, " << threads << " thread(s)") {
        const auto make = [&] {
          auto p = material::paper_table_1();
          simulation::simulation<> sim(
              p.table, {.time_step = 4e-7, .skin = skin, .resort_interval = 3, .threads = threads});
          for (const auto& x : triaxial::fill_cylinder({.count = 500,
                               .radius = 0.0015,
                               .cylinder_radius = 0.01,
                               .spacing = 1.02,
                               .jitter = 0.01,
                               .speed = 1.0,
                               .seed = 5,
                               .material = p.glass}))
            sim.add_particle(x);
          sim.add_plane({.name = "floor", .material = p.loading_plate});
          sim.add_cylinder({.name = "mould", .radius = 0.01, .material = p.glass});
          // A few particles far faster than the rest: the largest speed jumps when they collide.
          for (std::size_t i = 3; i < sim.particles().size(); i += 97) sim.particles().velocity.z[i] -= 4;
          return sim;
        };
        auto by_run = make(), by_step = make();
        by_run.run(1500);
        for (int k = 0; k < 1500; ++k) by_step.step();
        REQUIRE(by_step.neighbours().rebuilds() > (skin < 1e-5 ? 300u : 30u));
        CHECK(state_differences(by_run, by_step) == 0);
        CHECK(by_run.profile().drifted_ahead == 1499);
      }
    }
  }
}
