// SPDX-License-Identifier: MIT
// Simulations the tests of simulation<> share.
#pragma once

#include <granulartriax/granulartriax.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>

namespace granulartriax::test {

/// A column of n beads on a square lattice with a particle of 0.65 mm radius at the centre of
/// each lattice square of every layer (inside the mould): two size classes side by side in space,
/// as beads beside a membrane, each small particle within the skin of four beads.
inline simulation::simulation<> mixed_column(std::size_t n, int threads, std::size_t resort_interval,
                                             real speed = 0.05) {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table,
                               {.time_step = 1e-7, .resort_interval = resort_interval, .threads = threads});
  const real r = 0.0015, small = 0.00065, a = 1.05 * 2 * r, mould = 0.01;
  for (const auto& x : triaxial::fill_cylinder({.count = n,
                       .radius = r,
                       .cylinder_radius = mould,
                       .spacing = 1.05,
                       .jitter = 0,
                       .speed = speed,
                       .seed = 3,
                       .material = p.glass})) {
    sim.add_particle(x);
    auto centre = x;
    centre.position += vec3(a / 2, a / 2, 0);
    centre.radius = small;
    if (centre.position.head<2>().norm() < mould - 2 * small) sim.add_particle(centre);
  }
  sim.add_plane({.name = "floor", .material = p.loading_plate});
  sim.add_cylinder({.name = "mould", .radius = mould, .material = p.glass});
  return sim;
}

}  // namespace granulartriax::test
