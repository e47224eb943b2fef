// SPDX-License-Identifier: MIT
// Second TU of the link test.
#include <granulartriax/granulartriax.hpp>

double second_unit() {
  using namespace granulartriax;
  simulation::simulation<> sim(material::paper_table_1().table, {.time_step = 1e-7});
  sim.add_particle({.position = vec3(0, 0, 0.002), .radius = 0.0015});
  sim.add_plane({.name = "floor"});
  sim.run(10);
  return integrate::rayleigh_time_step(0.0015, 70e9, 0.22, 2500);
}
