// SPDX-License-Identifier: MIT
// Hertz normal impact without damping against the analytic values of Chung & Ooi (2011)
// tests 1-3 and the paper's glass beads (reference/verification.md). Expected numbers are the
// reference table's, not recomputed here.
#include "impact.hpp"

#include <catch2/catch.hpp>

using namespace granulartriax;

namespace {

struct hertz_case {
  const char* name;
  double radius, speed, youngs, poisson, density;
  bool on_plane;
  double overlap_um, force_n, time_us;  // reference/verification.md
};

const hertz_case cases[] = {
    {"test 1 glass pair", 0.010, 20, 4.8e10, 0.20, 2800, false, 274.1, 1.0697e4, 40.34},
    {"test 1 limestone pair", 0.010, 20, 2.0e10, 0.25, 2500, false, 368.3, 7.108e3, 54.20},
    {"test 2 Al alloy on plane", 0.1, 0.2, 7.0e10, 0.30, 2699, true, 49.72, 1.1370e4, 731.6},
    {"test 2 Mg alloy on plane", 0.1, 0.2, 4.0e10, 0.35, 1800, true, 52.12, 7.233e3, 767.0},
    {"test 3 Al oxide on plane", 0.0025, 3.9, 3.8e11, 0.23, 4000, true, 8.089, 615.4, 6.104},
    {"test 3 cast iron on plane", 0.0025, 3.9, 1.0e11, 0.25, 7000, true, 17.19, 506.8, 12.97},
    {"paper 3 mm glass pair 0.1 m/s", 0.0015, 0.1, 70e9, 0.22, 2500, false, 0.4858, 0.4547, 14.30},
    {"paper 3 mm glass pair 1 m/s", 0.0015, 1.0, 70e9, 0.22, 2500, false, 3.065, 7.207, 9.020},
};

}  // namespace

TEST_CASE("Hertz impact: peak force, peak overlap and contact time within 1% of analytic",
          "[numeric][hertz]") {
  for (const hertz_case& c : cases) {
    SECTION(c.name) {
      material::material_table table;
      const auto m = table.add({"sphere", c.youngs, c.poisson, c.density});
      const auto rigid = table.add(test::rigid_material());
      const double dt = c.time_us * 1e-6 / 4000;
      simulation::simulation<test::undamped_policies> sim(table, {.time_step = dt, .gravity = vec3::Zero()});
      const double gap = 1e-3 * c.radius;
      if (c.on_plane) {
        sim.add_particle({.position = vec3(0, 0, c.radius + gap),
                          .radius = c.radius,
                          .material = m,
                          .velocity = vec3(0, 0, -c.speed)});
        sim.add_plane({.name = "plane", .material = rigid});
      } else {
        sim.add_particle({.position = vec3(-c.radius - gap, 0, 0),
                          .radius = c.radius,
                          .material = m,
                          .velocity = vec3(0.5 * c.speed, 0, 0)});
        sim.add_particle({.position = vec3(c.radius + gap, 0, 0),
                          .radius = c.radius,
                          .material = m,
                          .velocity = vec3(-0.5 * c.speed, 0, 0)});
      }
      const auto r = test::run_impact(sim, !c.on_plane, 10 * c.time_us * 1e-6 + 4 * gap / c.speed);
      INFO(c.name << ": overlap " << r.peak_overlap << " force " << r.peak_force << " time "
                  << r.contact_time);
      CHECK(r.peak_overlap == Approx(c.overlap_um * 1e-6).epsilon(0.01));
      CHECK(r.peak_force == Approx(c.force_n).epsilon(0.01));
      CHECK(r.contact_time == Approx(c.time_us * 1e-6).epsilon(0.01));
      // Undamped: the spheres part as fast as they met.
      CHECK(r.relative_normal_out == Approx(c.speed).epsilon(1e-3));
    }
  }
}
