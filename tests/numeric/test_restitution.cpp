// SPDX-License-Identifier: MIT
// The damping of the paper's eq. 3-4 reproduces the input coefficient of restitution
// (reference/verification.md, "Restitution"; Chung & Ooi test 3 sweeps e).
#include "impact.hpp"

#include <catch2/catch.hpp>

using namespace granulartriax;

TEST_CASE("restitution: measured -v_out/v_in equals the input e within 1%", "[numeric][restitution]") {
  const double radius = 0.0025, speed = 3.9;  // Chung & Ooi test 3, Al oxide
  for (double e : {0.3, 0.5, 0.7, 0.9}) {
    for (bool on_plane : {false, true}) {
      DYNAMIC_SECTION("e = " << e << (on_plane ? ", sphere on plane" : ", sphere on sphere")) {
        material::material_table table;
        const auto m = table.add({"alumina", 3.8e11, 0.23, 4000});
        const auto rigid = table.add(test::rigid_material());
        table.set_pair(m, m, {e, 0.0, 0.0});
        table.set_pair(m, rigid, {e, 0.0, 0.0});
        simulation::simulation<> sim(table, {.time_step = 2e-9, .gravity = vec3::Zero()});
        const double gap = 1e-6;
        if (on_plane) {
          sim.add_particle({.position = vec3(0, 0, radius + gap),
                            .radius = radius,
                            .material = m,
                            .velocity = vec3(0, 0, -speed)});
          sim.add_plane({.name = "plane", .material = rigid});
        } else {
          sim.add_particle({.position = vec3(-radius - gap, 0, 0),
                            .radius = radius,
                            .material = m,
                            .velocity = vec3(0.5 * speed, 0, 0)});
          sim.add_particle({.position = vec3(radius + gap, 0, 0),
                            .radius = radius,
                            .material = m,
                            .velocity = vec3(-0.5 * speed, 0, 0)});
        }
        const auto r = test::run_impact(sim, !on_plane, 1e-4);
        CHECK(r.relative_normal_out / speed == Approx(e).epsilon(0.01));
      }
    }
  }
}
