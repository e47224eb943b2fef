// SPDX-License-Identifier: MIT
// linear_bond: the force law on its own, without a simulation.
#include <granulartriax/bond/linear_bond.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace granulartriax;
using namespace granulartriax::bond;
using Catch::Matchers::Contains;

namespace {
bond_geometry along_x(real length, real rest) {
  bond_geometry g;
  g.normal = vec3::UnitX();
  g.length = length;
  g.rest_length = rest;
  g.lever_i = g.lever_j = 0.5 * length;
  return g;
}
}  // namespace

TEST_CASE("linear_bond: the defaults are the paper's stiffnesses and pass validation", "[bond][law]") {
  const linear_bond law;
  CHECK(law.normal_stiffness == 300);
  CHECK(law.tangential_stiffness == 150);
  CHECK(law.normal_damping == 0);
  CHECK(law.tangential_damping == 0);
  CHECK_NOTHROW(law.validate());
  CHECK_NOTHROW(linear_bond{.tangential_stiffness = 0}.validate());  // central springs only
}

TEST_CASE("linear_bond: a parameter out of range is refused by name", "[bond][law][errors]") {
  CHECK_THROWS_WITH(linear_bond{.normal_stiffness = 0}.validate(), Contains("normal_stiffness"));
  CHECK_THROWS_WITH(linear_bond{.normal_stiffness = -300}.validate(), Contains("normal_stiffness"));
  CHECK_THROWS_WITH(linear_bond{.tangential_stiffness = -1}.validate(), Contains("tangential_stiffness"));
  CHECK_THROWS_WITH(linear_bond{.normal_damping = -1e-3}.validate(), Contains("normal_damping"));
  CHECK_THROWS_WITH(linear_bond{.tangential_damping = NAN}.validate(), Contains("tangential_damping"));
  CHECK_THROWS_AS(linear_bond{.normal_stiffness = INFINITY}.validate(), config_error);
}

TEST_CASE("linear_bond: the normal force is -k_n (d - d0) n: tension pulls i to j, compression pushes",
          "[bond][law]") {
  const linear_bond law{.normal_stiffness = 300, .tangential_stiffness = 150};
  vec3 spring = vec3::Zero();
  // i sits at +x of j; stretched by 10 um: i is pulled back along -x with 300 * 1e-5 = 3 mN.
  bond_result r = law.evaluate(along_x(1.01e-3, 1e-3), vec3::Zero(), 1e-6, spring);
  CHECK(r.force.x() == Approx(-3e-3).epsilon(1e-9));
  CHECK(r.force.tail<2>().norm() == 0);
  CHECK(r.torque_i.norm() == 0);
  r = law.evaluate(along_x(0.99e-3, 1e-3), vec3::Zero(), 1e-6, spring);
  CHECK(r.force.x() == Approx(3e-3).epsilon(1e-9));
  r = law.evaluate(along_x(1e-3, 1e-3), vec3::Zero(), 1e-6, spring);
  CHECK(r.force.norm() == 0);
}

TEST_CASE("linear_bond: the normal damping is -eta_n v_n and does not touch the spring", "[bond][law]") {
  const linear_bond law{.normal_damping = 2e-3};
  vec3 spring = vec3::Zero();
  const bond_result r = law.evaluate(along_x(1e-3, 1e-3), vec3(0.5, 0, 0), 1e-6, spring);
  CHECK(r.force.x() == Approx(-1e-3));
  CHECK(spring.norm() == 0);
}

TEST_CASE("linear_bond: the tangential spring integrates v_t dt and resists it with k_t", "[bond][law]") {
  const linear_bond law{.normal_stiffness = 300, .tangential_stiffness = 150, .tangential_damping = 1e-4};
  vec3 spring = vec3::Zero();
  const vec3 v(0.2, 0.1, 0);  // 0.2 m/s along the bond, 0.1 m/s across it (y)
  const real dt = 1e-6;
  bond_result r;
  for (int s = 0; s < 50; ++s) r = law.evaluate(along_x(1e-3, 1e-3), v, dt, spring);
  // Only the tangential part accumulates: 50 steps * 0.1 m/s * 1 us = 5 um along y.
  CHECK(spring.y() == Approx(5e-6).epsilon(1e-12));
  CHECK(spring.x() == 0);
  CHECK(r.force.y() == Approx(-150 * 5e-6 - 1e-4 * 0.1).epsilon(1e-12));
  // The tangential force acts at the contact point x_i - lever_i n: torque_i = -lever_i n x F_t,
  // and j (whose lever points the other way) feels the same torque about its own centre.
  const vec3 ft(0, r.force.y(), 0);
  CHECK((r.torque_i - (-0.5e-3 * vec3::UnitX().cross(ft))).norm() < 1e-18);
  CHECK((r.torque_j - r.torque_i).norm() < 1e-18);
  CHECK(r.torque_i.z() > 0);  // F_t along -y, applied on the -x side of i's centre: +z
}

TEST_CASE("linear_bond: forces and torques of a bond balance (no net force, no net moment)", "[bond][law]") {
  const linear_bond law{.normal_stiffness = 300,
                        .tangential_stiffness = 150,
                        .normal_damping = 1e-3,
                        .tangential_damping = 1e-3};
  const vec3 xi(0.3e-3, 0.8e-3, -0.2e-3), xj(-0.4e-3, 0.1e-3, 0.3e-3);
  const real ri = 0.5e-3, rj = 0.3e-3;
  bond_geometry g;
  const vec3 dx = xi - xj;
  g.length = dx.norm();
  g.normal = dx / g.length;
  g.rest_length = 0.9 * g.length;
  g.lever_i = g.length * ri / (ri + rj);
  g.lever_j = g.length - g.lever_i;
  vec3 spring(1e-6, -2e-6, 0.5e-6);
  const bond_result r = law.evaluate(g, vec3(0.1, -0.3, 0.2), 1e-6, spring);
  // Force F on i, -F on j, both at the same contact point c; the moment about the origin is
  // x_i x F + torque_i + x_j x (-F) + torque_j, which must vanish.
  const vec3 moment = xi.cross(r.force) + r.torque_i - xj.cross(r.force) + r.torque_j;
  CHECK(moment.norm() < 1e-15 * r.force.norm());
  CHECK(std::abs(spring.dot(g.normal)) < 1e-18);  // the spring lies in the tangent plane
}

TEST_CASE("linear_bond: the spring turns with the bond and keeps its length", "[bond][law]") {
  vec3 spring(0, 1e-6, 0);
  const vec3 n = vec3(1, 1, 0).normalized();  // the bond turned by 45 degrees about z
  rotate_and_advance(spring, n, vec3::Zero(), 1e-6);
  CHECK(std::abs(spring.dot(n)) < 1e-20);
  CHECK(spring.norm() == Approx(1e-6));
  CHECK(spring.y() > 0);
}
