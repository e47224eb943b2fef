// SPDX-License-Identifier: MIT
// Bonds in the step allocate nothing once the run is going, re-sorts included (operator new is
// counted; the replacement serves the whole test_unit_bond executable but counts only here).
#include <granulartriax/bond/bond.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "allocation_counter.hpp"

using namespace granulartriax;

TEST_CASE("attach: no allocation in a step with bonds, re-sorts included", "[bond][attach][allocation]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(
      p.table, {.time_step = 1e-6, .gravity = vec3::Zero(), .resort_interval = 1, .threads = 1});
  // A drifting, vibrating patch of bonded particles: rebuilds and re-sorts every few dozen steps.
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x)
      sim.add_particle({.position = vec3((x + 0.5 * (y % 2)) * 1e-3, y * std::sqrt(3.0) / 2 * 1e-3, 0),
                        .radius = 0.4e-3,
                        .material = p.membrane,
                        .groups = storage::group_membrane,
                        .velocity = vec3(1, 0.5, 0.01 * ((x * 7 + y * 3) % 5 - 2))});
  bond::bond_list bonds;
  bonds.form_within(sim.particles(), 1.5, storage::group_membrane);
  bond::attach(sim, bonds, bond::linear_bond{.normal_damping = 1e-4});
  sim.run(500);  // containers reach their working size
  const std::size_t rebuilds = sim.neighbours().rebuilds();
  test::counting_allocations = true;
  sim.run(1000);
  test::counting_allocations = false;
  INFO("rebuilds during the counted steps: " << sim.neighbours().rebuilds() - rebuilds);
  CHECK(sim.neighbours().rebuilds() > rebuilds + 5);
  CHECK(test::allocations == 0);
}
