// SPDX-License-Identifier: MIT
// hexagonal_strip and the lattice's plane-stress constants.
#include <granulartriax/bond/bond.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/membrane/membrane.hpp>
#include <granulartriax/simulation/simulation.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace granulartriax;
using Catch::Matchers::Contains;

TEST_CASE("hexagonal_strip: the paper's 8 mm x 4 mm strip of 0.5 mm particles", "[membrane][strip]") {
  auto p = material::paper_table_1();
  const membrane::hexagonal_strip strip({.particle_radius = 0.5e-3, .material = p.membrane});
  const auto& l = strip.layout();
  CHECK(l.rows == 5);     // 4 mm / 0.866 mm = 4.6
  CHECK(l.per_row == 9);  // 8 mm / 1 mm + 1
  CHECK(l.particles == 45);
  CHECK(l.bonds == 5 * 8 + 4 * 17);
  CHECK(l.width == Approx(5 * std::sqrt(3.0) / 2 * 1e-3));
  CHECK(l.gauge_length == Approx(8e-3));
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  bond::bond_list bonds;
  const auto r = membrane::build(sim, strip, bonds);
  CHECK(r.bonds == l.bonds);
  const auto count = bonds.bonds_per_particle(sim.particles().size());
  std::size_t left = 0, right = 0;
  for (std::size_t k = 0; k < sim.particles().size(); ++k) {
    const auto g = sim.particles().groups[k];
    const double x = sim.particles().position.x[k];
    if (g & storage::group_bottom_ring) {
      ++left;
      CHECK(x <= 0.5e-3 + 1e-15);
      CHECK((g & storage::group_fixed));
    }
    if (g & storage::group_top_ring) {
      ++right;
      CHECK(x >= 8e-3 - 1e-15);
      CHECK((g & storage::group_fixed));
    }
    const double y = sim.particles().position.y[k];
    const bool edge = (g & (storage::group_bottom_ring | storage::group_top_ring)) || y < 1e-6 || y > 3.4e-3;
    if (!edge) CHECK(count[k] == 6);
  }
  CHECK(left == 5);
  CHECK(right == 5);
  // Neighbours touch without overlapping at rest.
  sim.prepare();
  CHECK(sim.pair_stats().worst_overlap_ratio < 1e-12);
  for (std::size_t k = 0; k < bonds.size(); ++k) CHECK(bonds.rest_length(k) == Approx(1e-3));
}

TEST_CASE("hexagonal_strip: bad parameters are refused by name", "[membrane][strip][errors]") {
  CHECK_THROWS_WITH(membrane::hexagonal_strip({.particle_radius = 0}), Contains("particle_radius"));
  CHECK_THROWS_WITH(membrane::hexagonal_strip({.length = 1e-4}), Contains("length"));
  CHECK_THROWS_WITH(membrane::hexagonal_strip({.width = -1}), Contains("width"));
  CHECK_THROWS_WITH(membrane::hexagonal_strip({.bond_formation_factor = -1}),
                    Contains("bond_formation_factor"));
}

TEST_CASE("lattice moduli: the triangular lattice's plane-stress constants", "[membrane][stiffness]") {
  // Central springs only: the classical E t = 2 k / sqrt(3), nu = 1/3, lambda = mu = sqrt(3) k / 4.
  const auto c = membrane::hexagonal_lattice_moduli(300, 0);
  CHECK(c.youngs_thickness == Approx(2 * 300 / std::sqrt(3.0)));
  CHECK(c.poisson_ratio == Approx(1.0 / 3.0));
  CHECK(c.lame_thickness == Approx(c.shear_thickness));
  // The paper's bonds.
  const auto m = membrane::hexagonal_lattice_moduli(bond::linear_bond{});
  CHECK(m.youngs_thickness == Approx(2 * std::sqrt(3.0) * 300 * 450 / 1050));
  CHECK(m.youngs_thickness == Approx(445.37).epsilon(1e-4));
  CHECK(m.poisson_ratio == Approx(1.0 / 7.0));
  // Consistency of the 2D isotropic relations: E = 4 mu (lambda + mu) / (lambda + 2 mu),
  // nu = lambda / (lambda + 2 mu), mu = E / (2 (1 + nu)).
  for (double kt : {0.0, 75.0, 150.0, 300.0, 600.0}) {
    const auto q = membrane::hexagonal_lattice_moduli(300, kt);
    const double l = q.lame_thickness, u = q.shear_thickness;
    CHECK(q.youngs_thickness == Approx(4 * u * (l + u) / (l + 2 * u)));
    CHECK(q.poisson_ratio == Approx(l / (l + 2 * u)).margin(1e-15));
    CHECK(u == Approx(q.youngs_thickness / (2 * (1 + q.poisson_ratio))));
  }
  CHECK(membrane::hexagonal_lattice_moduli(300, 300).poisson_ratio == Approx(0).margin(1e-15));
  CHECK(membrane::strip_stiffness(m, 4e-3, 8e-3) == Approx(m.youngs_thickness / 2));
  CHECK_THROWS_WITH(membrane::hexagonal_lattice_moduli(0, 150), Contains("normal_stiffness"));
  CHECK_THROWS_WITH(membrane::hexagonal_lattice_moduli(300, -1), Contains("tangential_stiffness"));
  CHECK_THROWS_WITH(membrane::strip_stiffness(m, 0, 8e-3), Contains("width"));
}
