// SPDX-License-Identifier: MIT
// The three confinement policies press the paper's membrane (0.5 mm particles, 300/150 N/m
// bonds) onto a rigid core; the contact pressure on the core, measured from the particles'
// overlaps through the Hertz law written out here (eq. 1), must be the asked P within 2 %, at
// 100 kPa and at 50 kPa, and the lattice must hold together.
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace granulartriax;

namespace {

enum class policy { radial_body_force, servo_cylinder, follower_pressure };

const char* name(policy p) {
  switch (p) {
  case policy::radial_body_force:
    return "radial_body_force";
  case policy::servo_cylinder:
    return "servo_cylinder";
  case policy::follower_pressure:
    return "follower_pressure";
  }
  return "?";
}

struct measured {
  real window_pressure = 0;  ///< from the overlaps of the particles in the middle half [Pa]
  real kernel_normal_force = 0, hertz_normal_force = 0;  ///< on the core, all particles [N]
  real worst_bond_stretch = 0;  ///< max over bonds of distance / (1.5 (r_i + r_j)) [-]
};

measured press_membrane_on_core(policy which, real pressure) {
  const real core = 0.01, rm = 0.5e-3, h = 0.02;
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = 2e-6, .gravity = vec3::Zero(), .threads = 1});
  sim.add_plane(
      {.name = "bottom", .point = vec3::Zero(), .normal = vec3::UnitZ(), .material = paper.loading_plate});
  sim.add_plane(
      {.name = "top", .point = vec3(0, 0, h), .normal = -vec3::UnitZ(), .material = paper.loading_plate});
  sim.add_cylinder({.name = "core",
                    .radius = core,
                    .material = paper.loading_plate,
                    .side = geometry::cylinder_side::outside});
  const membrane::hexagonal_membrane lattice({.radius = core + rm,
                                              .z_bottom = rm,
                                              .z_top = h - rm,
                                              .particle_radius = rm,
                                              .material = paper.membrane});
  bond::bond_list bonds;
  const membrane::build_result b = membrane::build(sim, lattice, bonds);
  bond::attach(sim, bonds, bond::linear_bond{});
  const confinement::linear_ramp ramp{0, 0.02};
  std::optional<confinement::radial_body_force> a;
  std::optional<confinement::servo_cylinder> servo;
  std::optional<confinement::follower_pressure> c;
  switch (which) {
  case policy::radial_body_force:
    a.emplace(confinement::radial_body_force_params{.pressure = pressure,
                                                    .initial_radius = core + rm,
                                                    .initial_height = h,
                                                    .loaded_radius = core,
                                                    .ramp = ramp});
    a->install(sim);
    break;
  case policy::servo_cylinder:
    // The wall covers the free rings only (the clamped end rings would take its load, not the
    // core): from half a pitch above the bottom ring to half a pitch below the top one.
    sim.add_cylinder({.name = "servo",
                      .radius = core + 2 * rm,
                      .z_min = rm + lattice.layout().pitch / 2,
                      .z_max = h - rm - lattice.layout().pitch / 2,
                      .material = paper.loading_plate});
    servo.emplace(confinement::servo_cylinder_params{.pressure = pressure,
                                                     .gain = 4e-8,
                                                     .max_speed = 0.01,
                                                     .ramp = ramp,
                                                     .cylinder = 1,
                                                     .surface_offset = 2 * rm});
    servo->install(sim);
    break;
  case policy::follower_pressure:
    c.emplace(confinement::follower_pressure_params{.pressure = pressure,
                                                    .ramp = ramp,
                                                    .area_scale = core / (core + rm)},
              lattice.triangles(b.first));
    c->install(sim);
    break;
  }
  sim.run(static_cast<std::size_t>(0.06 / sim.time_step()));

  // Pressure on the core from the overlaps, outside the code: F = 4/3 E* sqrt(R) d^1.5 with R = r_m
  // (a sphere on a wall), E* = 1 / (2 (1 - nu^2) / E) for membrane and plate alike (0.25 GPa, 0.25).
  const auto& mem = paper.table[paper.membrane];
  const real e_star = mem.youngs_modulus / (2 * (1 - mem.poisson_ratio * mem.poisson_ratio));
  const auto& s = sim.particles();
  const auto& layout = lattice.layout();
  measured m;
  real window_force = 0;
  std::size_t window_particles = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const real rho = std::hypot(s.position.x[i], s.position.y[i]);
    const real overlap = core + s.radius[i] - rho;
    const real f = overlap > 0 ? 4.0 / 3.0 * e_star * std::sqrt(s.radius[i]) * std::pow(overlap, 1.5) : 0;
    m.hertz_normal_force += f;
    if (s.position.z[i] > h / 4 && s.position.z[i] < 3 * h / 4) {
      window_force += f;
      ++window_particles;
    }
  }
  // The particles of the window stand for their rings' share of the core's surface.
  const real window_rings = static_cast<real>(window_particles) / static_cast<real>(layout.per_ring);
  m.window_pressure = window_force / (2 * std::numbers::pi * core * window_rings * layout.pitch);
  m.kernel_normal_force = sim.cylinder_load(0).normal_force;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const index_t i = bonds.i(k), j = bonds.j(k);
    m.worst_bond_stretch = std::max(m.worst_bond_stretch, (s.position(i) - s.position(j)).norm() /
                                                              (1.5 * (s.radius[i] + s.radius[j])));
  }
  return m;
}

}  // namespace

TEST_CASE("each confinement policy presses a membrane onto a rigid core with the asked pressure") {
  for (const policy p : {policy::radial_body_force, policy::servo_cylinder, policy::follower_pressure})
    for (const real pressure : {100e3, 50e3}) {
      const measured m = press_membrane_on_core(p, pressure);
      INFO(name(p) << " at " << pressure << " Pa: window pressure " << m.window_pressure << " Pa");
      CHECK(m.window_pressure == Approx(pressure).epsilon(0.02));
      // The wall kernel's normal-force sum is the Hertz sum (damping gone at rest).
      CHECK(m.kernel_normal_force == Approx(m.hertz_normal_force).epsilon(0.01));
      // The lattice held: no bonded pair beyond the bond formation radius.
      CHECK(m.worst_bond_stretch < 1.0);
    }
}
