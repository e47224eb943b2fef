// SPDX-License-Identifier: MIT
// Nothing allocates inside a step once the run is going: global operator new is counted.
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>

#include "allocation_counter.hpp"

using namespace granulartriax;

TEST_CASE("simulation: no allocation in the step, rebuilds and re-sorts included",
          "[simulation][allocation]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 4e-7, .resort_interval = 2, .threads = 1});
  for (const auto& x : triaxial::fill_cylinder({.count = 500,
                       .radius = 0.0015,
                       .cylinder_radius = 0.01,
                       .spacing = 1.05,
                       .jitter = 0.01,
                       .speed = 0.05,
                       .seed = 3,
                       .material = p.glass}))
    sim.add_particle(x);
  sim.add_plane({.name = "floor", .material = p.glass});
  sim.add_cylinder({.name = "mould", .radius = 0.01, .material = p.glass});
  sim.run(20000);  // the pour settles; containers reach their working size
  const std::size_t rebuilds = sim.neighbours().rebuilds();
  test::counting_allocations = true;
  sim.run(5000);
  test::counting_allocations = false;
  INFO("rebuilds during the counted steps: " << sim.neighbours().rebuilds() - rebuilds);
  CHECK(sim.neighbours().rebuilds() > rebuilds);
  CHECK(test::allocations == 0);
}
