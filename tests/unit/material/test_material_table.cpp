// SPDX-License-Identifier: MIT
// Material validation and the mixed constants, against hand-computed values.
#include <granulartriax/material/material.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace granulartriax;
using Catch::Matchers::Contains;

TEST_CASE("material_table: E*, G* and beta of the paper's glass pair", "[material]") {
  const auto p = material::paper_table_1();
  const auto& c = p.table.constants(p.glass, p.glass);
  // verification.md: E* = 3.678e10 Pa for two 70 GPa, nu 0.22 glass beads.
  CHECK(c.effective_youngs == Approx(3.678e10).epsilon(1e-3));
  // G = 70e9 / 2.44 = 2.8689e10; G* = G / (2 (2 - 0.22)) = 8.0586e9 Pa.
  CHECK(c.effective_shear == Approx(8.0586e9).epsilon(1e-4));
  // beta = ln 0.7 / sqrt(ln^2 0.7 + pi^2) = -0.113 5
  CHECK(c.beta == Approx(-0.11282).epsilon(1e-3));
  CHECK(c.static_friction == 0.5);
  CHECK(c.rolling_friction == 0.01);
  const auto& gm = p.table.constants(p.glass, p.membrane);
  CHECK(gm.restitution == 0.5);
  CHECK(gm.static_friction == 0.1);
  CHECK(p.table.constants(p.membrane, p.glass).effective_youngs == gm.effective_youngs);
}

TEST_CASE("material_table: bad input names the parameter", "[material][errors]") {
  material::material_table t;
  CHECK_THROWS_WITH(t.add({"a", -1, 0.3, 1000}), Contains("Young's modulus") && Contains("'a'"));
  CHECK_THROWS_WITH(t.add({"b", 1e9, 0.5, 1000}), Contains("Poisson ratio"));
  CHECK_THROWS_WITH(t.add({"c", 1e9, -1.0, 1000}), Contains("Poisson ratio"));
  CHECK_THROWS_WITH(t.add({"d", 1e9, 0.3, 0}), Contains("density"));
  const auto m = t.add({"ok", 1e9, 0.3, 1000});
  CHECK_THROWS_AS(t.set_pair(m, m, {0.0, 0.5, 0.0}), config_error);
  CHECK_THROWS_WITH(t.set_pair(m, m, {1.1, 0.5, 0.0}), Contains("restitution"));
  CHECK_THROWS_WITH(t.set_pair(m, m, {0.5, -0.1, 0.0}), Contains("static friction"));
  CHECK_THROWS_WITH(t.set_pair(m, m, {0.5, 0.1, -0.01}), Contains("rolling friction"));
  CHECK_THROWS_AS(t.set_pair(m, 7, {0.5, 0.1, 0.0}), config_error);
  CHECK_THROWS_WITH(t.find("nothing"), Contains("nothing"));
}

TEST_CASE("material_table: adding a material keeps the pairs already set", "[material]") {
  material::material_table t;
  const auto a = t.add({"a", 1e9, 0.3, 1000});
  t.set_pair(a, a, {0.6, 0.4, 0.02});
  const auto b = t.add({"b", 2e9, 0.25, 1200});
  CHECK(t.pair(a, a).restitution == 0.6);
  CHECK(t.constants(a, a).static_friction == 0.4);
  CHECK_FALSE(t.pair_is_set(a, b));
  CHECK(t.constants(a, b).restitution == 1.0);
}
