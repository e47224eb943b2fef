// SPDX-License-Identifier: MIT
// 2,000 of the paper's 3 mm glass beads poured into the 38 mm mould come to rest, and the
// packing fraction of the bulk lies between random loose (0.55) and random close (0.64)
// packing (reference/verification.md, "Packing").
#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>
#include <granulartriax/triaxial/settle.hpp>

#include <catch2/catch.hpp>

using namespace granulartriax;

TEST_CASE("settling: poured glass beads rest at a packing fraction between 0.55 and 0.64",
          "[numeric][packing]") {
  const double r = 0.0015, mould = 0.019;
  auto paper = material::paper_table_1();
  // dt = 0.49 of the Rayleigh step (1.525 us): a pour needs no more accuracy than that.
  simulation::simulation<> sim(paper.table, {.time_step = 7.5e-7});
  for (const auto& p : triaxial::fill_cylinder({.count = 2000,
                       .radius = r,
                       .cylinder_radius = mould,
                       .spacing = 1.08,
                       .jitter = 0.035,
                       .speed = 0.3,
                       .seed = 42,
                       .material = paper.glass}))
    sim.add_particle(p);
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = mould, .material = paper.glass});
  const auto settled = triaxial::settle(sim, {.energy_ratio = 1e-4, .min_time = 0.1, .max_time = 1.0});
  INFO("settled after " << settled.time << " s, kinetic energy " << settled.kinetic_energy << " J");
  CHECK(settled.kinetic_energy < settled.threshold);
  double top = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) top = std::max(top, sim.particles().position.z[i]);
  const double d = 2 * r;
  const double phi = analysis::packing_fraction(
      sim.particles(), {.radius = mould - 2 * d, .z_min = 2 * d, .z_max = top - 2 * d}, d / 20);
  INFO("bulk packing fraction " << phi);
  CHECK(phi > 0.55);
  CHECK(phi < 0.64);
  // At rest the floor and the mould carry the whole weight.
  double weight = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) weight += sim.particles().mass(i) * 9.81;
  CHECK(-(sim.plane_load(0).force.z() + sim.cylinder_load(0).force.z()) == Approx(weight).epsilon(0.05));
}
