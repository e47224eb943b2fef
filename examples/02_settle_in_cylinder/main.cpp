// SPDX-License-Identifier: MIT
// Example 02: pours the paper's 3 mm glass beads into the 38 mm mould, lets them settle under
// gravity, reports the packing fraction of the bulk and writes the packing as a snapshot CSV and
// a VTU file for ParaView.
//   02_settle_in_cylinder [COUNT] [OUTPUT_STEM]     (defaults: 2000 settled_packing)
#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/io/vtu.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>
#include <granulartriax/triaxial/settle.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace granulartriax;

int main(int argc, char** argv) try {
  const std::size_t count = argc > 1 ? std::stoul(argv[1]) : 2000;
  const std::string stem = argc > 2 ? argv[2] : "settled_packing";
  const real bead_radius = 0.0015, mould_radius = 0.019;

  auto paper = material::paper_table_1();
  // dt = 0.49 of the Rayleigh step of a 3 mm glass bead (1.525 us): enough for a pour.
  simulation::simulation<> sim(paper.table, {.time_step = 7.5e-7});
  for (const auto& p : triaxial::fill_cylinder({.count = count,
                       .radius = bead_radius,
                       .cylinder_radius = mould_radius,
                       .spacing = 1.08,
                       .jitter = 0.035,
                       .speed = 0.3,
                       .seed = 42,
                       .material = paper.glass}))
    sim.add_particle(p);
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = mould_radius, .material = paper.glass});

  std::printf("pouring %zu glass beads (d = 3 mm) into a mould of radius %.0f mm, dt = %.2g s\n", count,
              1e3 * mould_radius, sim.time_step());
  const auto t0 = std::chrono::steady_clock::now();
  const auto settled = triaxial::settle(sim, {.energy_ratio = 1e-4, .min_time = 0.1, .max_time = 1.0});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("settled after %.4f s (%zu steps): kinetic energy %.3g J < %.3g J (1e-4 N m g d)\n",
              settled.time, settled.steps, settled.kinetic_energy, settled.threshold);
  std::printf("wall time %.1f s: %.3g particle-steps per second on %d thread(s)\n", wall,
              static_cast<double>(count * settled.steps) / wall, sim.threads());

  real top = 0;
  for (std::size_t i = 0; i < count; ++i) top = std::max(top, sim.particles().position.z[i]);
  // The bulk: two diameters away from the floor, the wall and the free surface.
  const real d = 2 * bead_radius;
  const real phi = analysis::packing_fraction(
      sim.particles(), {.radius = mould_radius - 2 * d, .z_min = 2 * d, .z_max = top - 2 * d}, d / 20);
  std::printf("packing fraction of the bulk: %.4f (random loose 0.55 ... random close 0.64)\n", phi);
  std::printf("coordination number: %.2f\n",
              2.0 * static_cast<double>(sim.pair_stats().contacts) / static_cast<double>(count));

  const io::snapshot snap = io::snapshot_of(sim.particles());
  io::write_snapshot_csv(stem + ".csv", snap,
                         "settled packing: 3 mm glass beads, mould radius 0.019 m, floor z = 0");
  io::write_particles_vtu(stem + ".vtu", snap);
  std::printf("wrote %s.csv and %s.vtu\n", stem.c_str(), stem.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "02_settle_in_cylinder: %s\n", e.what());
  return 1;
}
