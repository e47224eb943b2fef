// SPDX-License-Identifier: MIT
// The paper's body-force confinement (eq. 6-8) on a ring of free membrane particles.
#include <granulartriax/confinement/confinement.hpp>
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;
using Catch::Matchers::Contains;

namespace {

/// A cylinder of well separated membrane particles (no contacts), between two platens.
simulation::simulation<> membrane_cylinder(double radius, double height, int rings, int per_ring) {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 2e-6, .gravity = vec3::Zero()});
  for (int k = 0; k < rings; ++k)
    for (int j = 0; j < per_ring; ++j) {
      const double a = 2 * std::numbers::pi * j / per_ring;
      sim.add_particle(
          {.position = vec3(radius * std::cos(a), radius * std::sin(a), height * (k + 0.5) / rings),
           .radius = 5e-4,
           .material = p.membrane,
           .groups = storage::group_membrane});
    }
  sim.add_plane(
      {.name = "bottom", .point = vec3::Zero(), .normal = vec3::UnitZ(), .material = p.loading_plate});
  sim.add_plane(
      {.name = "top", .point = vec3(0, 0, height), .normal = -vec3::UnitZ(), .material = p.loading_plate});
  return sim;
}

}  // namespace

TEST_CASE("radial_body_force: after the ramp the forces sum to P 2 pi r0 h0 (eq. 6-7)", "[confinement]") {
  const double r0 = 0.019, h0 = 0.076, pressure = 100e3;
  auto sim = membrane_cylinder(r0, h0, 20, 60);
  // A ramp that ended before t = 0: the full force at once.
  confinement::radial_body_force conf(
      {.pressure = pressure, .initial_radius = r0, .initial_height = h0, .ramp = {-2, 1}});
  conf.install(sim);
  sim.prepare();
  double total = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const vec3 f = sim.particles().force(i);
    const vec3 radial(sim.particles().position.x[i], sim.particles().position.y[i], 0);
    CHECK(f.z() == 0);
    CHECK(f.normalized().dot(-radial.normalized()) == Approx(1.0));  // towards the axis
    total += f.norm();
  }
  CHECK(total == Approx(pressure * 2 * std::numbers::pi * r0 * h0).epsilon(1e-12));
  CHECK(conf.loaded_particles() == 1200);
}

TEST_CASE("radial_body_force: with loaded_radius the forces sum to P 2 pi r_surface h0", "[confinement]") {
  // Centres at r0 = 19.5 mm, the specimen's surface (the membrane's inner side) at 19 mm: the
  // total force must be P times the surface's area, not the centres' cylinder.
  const double r0 = 0.0195, surface = 0.019, h0 = 0.076, pressure = 100e3;
  auto sim = membrane_cylinder(r0, h0, 10, 40);
  confinement::radial_body_force conf({.pressure = pressure,
                                       .initial_radius = r0,
                                       .initial_height = h0,
                                       .loaded_radius = surface,
                                       .ramp = {-2, 1}});
  conf.install(sim);
  sim.prepare();
  double total = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) total += sim.particles().force(i).norm();
  CHECK(total == Approx(pressure * 2 * std::numbers::pi * surface * h0).epsilon(1e-12));
  CHECK_THROWS_WITH(
      confinement::radial_body_force(
          {.pressure = 1e5, .initial_radius = 0.01, .initial_height = 0.01, .loaded_radius = 0.02}),
      Contains("loaded_radius"));
}

TEST_CASE("radial_body_force: the force scales with r_t/r0 and (h0 - dh)/h0 (eq. 8) and ramps linearly",
          "[confinement]") {
  const double r0 = 0.019, h0 = 0.076;
  auto sim = membrane_cylinder(r0, h0, 4, 12);
  confinement::radial_body_force conf(
      {.pressure = 50e3, .initial_radius = r0, .initial_height = h0, .ramp = {0, 1}});
  conf.install(sim);
  const double f_init = 50e3 * 2 * std::numbers::pi * r0 * h0 / 48;
  CHECK(conf.initial_particle_force() == Approx(f_init));
  // Halfway through the ramp, particle 0 bulged by 10 %, the platens 20 % further apart.
  auto& s = sim.particles();
  s.position.x[0] *= 1.1;
  s.position.y[0] *= 1.1;
  sim.plane(1).point.z() = 1.2 * h0;  // platens 20 % apart further
  sim.prepare();
  CHECK(s.force(0).norm() == 0.0);  // t = 0: nothing yet
  // Hold the particles still (fixed: not kicked, zero velocity) until t = 0.5 s, then release
  // them and evaluate the forces there.
  for (std::size_t i = 0; i < s.size(); ++i) s.groups[i] |= storage::group_fixed;
  sim.run(static_cast<std::size_t>(std::llround(0.5 / sim.time_step())));
  for (std::size_t i = 0; i < s.size(); ++i) s.groups[i] &= ~storage::group_fixed;
  sim.prepare();
  CHECK(sim.time() == Approx(0.5).epsilon(1e-9));
  CHECK(s.force(0).norm() == Approx(0.5 * 1.2 * 1.1 * f_init).epsilon(1e-9));
  CHECK(s.force(1).norm() == Approx(0.5 * 1.2 * f_init).epsilon(1e-9));
}

TEST_CASE("radial_body_force: bad input names the parameter", "[confinement][errors]") {
  CHECK_THROWS_WITH(
      confinement::radial_body_force({.pressure = -1, .initial_radius = 0.01, .initial_height = 0.01}),
      Contains("pressure"));
  CHECK_THROWS_WITH(
      confinement::radial_body_force({.pressure = 1e5, .initial_radius = 0, .initial_height = 0.01}),
      Contains("initial_radius"));
  CHECK_THROWS_WITH(confinement::radial_body_force(
                        {.pressure = 1e5, .initial_radius = 0.01, .initial_height = 0.01, .ramp = {0, 0}}),
                    Contains("ramp time"));
  auto p = material::paper_table_1();
  simulation::simulation<> empty(p.table, {.time_step = 1e-6});
  empty.add_plane({.name = "bottom"});
  empty.add_plane({.name = "top", .point = vec3(0, 0, 0.1), .normal = -vec3::UnitZ()});
  confinement::radial_body_force conf({.pressure = 1e5, .initial_radius = 0.01, .initial_height = 0.01});
  CHECK_THROWS_WITH(conf.install(empty), Contains("no free membrane particle"));
}
