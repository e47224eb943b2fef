// SPDX-License-Identifier: MIT
// The sub-models' free functions, called without a simulation.
#include <granulartriax/contact/contact.hpp>
#include <granulartriax/material/presets.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace granulartriax;
using namespace granulartriax::contact;

TEMPLATE_TEST_CASE("hertz: F = 4/3 E* sqrt(R) delta^1.5 and S = dF/d delta", "[contact][hertz]", float,
                   double) {
  const TestType e = 3.678e10f, r = 7.5e-4f, d = 3.065e-6f;
  // verification.md: the paper's 3 mm pair at 1 m/s peaks at 3.065 um and 7.207 N.
  CHECK(hertz_force(e, r, d) == Approx(7.207).epsilon(1e-3));
  const TestType h = d * TestType(1e-3);
  const TestType numeric = (hertz_force(e, r, d + h) - hertz_force(e, r, d - h)) / (2 * h);
  CHECK(hertz_stiffness(e, r, d) == Approx(numeric).epsilon(1e-3));
}

TEST_CASE("restitution damping: coefficient is 2 sqrt(5/6) |beta| sqrt(S m)", "[contact][damping]") {
  const double beta = material::restitution_beta(0.5);
  CHECK(beta == Approx(std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + M_PI * M_PI)));
  CHECK(restitution_damping_coefficient(beta, 1e6, 1e-5) ==
        Approx(2 * std::sqrt(5.0 / 6.0) * -beta * std::sqrt(10.0)));
  CHECK(material::restitution_beta(1.0) == 0.0);
}

TEST_CASE("mindlin: the spring turns into the new tangent plane and keeps its length",
          "[contact][tangential]") {
  vec3 spring(1e-6, 0, 0);
  const vec3 n = vec3(1, 0, 1).normalized();  // the normal turned by 45 degrees
  rotate_and_advance_spring(spring, n, vec3::Zero(), 1e-7);
  CHECK(std::abs(spring.dot(n)) < 1e-18);
  CHECK(spring.norm() == Approx(1e-6));
  // Then it grows by v_t dt.
  const vec3 vt = vec3(0, 2, 0);
  rotate_and_advance_spring(spring, n, vt, 1e-7);
  CHECK((spring - (vec3(1e-6, 0, -1e-6) / std::sqrt(2.0) + vt * 1e-7)).norm() < 1e-15);
}

TEST_CASE("constant torque rolling: |tau| = mu_r F_n lever, with the elastic or the total F_n",
          "[contact][rolling]") {
  contact_geometry g;
  g.radius = 7.5e-4;
  g.lever_i = 1.4e-3;
  g.lever_j = 1.3e-3;
  normal_state ns;
  ns.elastic_force = 2.0;
  ns.total_force = -0.5;  // the tensile damping tail at the end of an impact
  material::pair_constants c;
  c.rolling_friction = 0.01;
  contact_result r;
  constant_torque_rolling{}.evaluate(c, g, ns, r);
  CHECK(r.rolling_i == Approx(0.01 * 2.0 * 1.4e-3));
  CHECK(r.rolling_j == Approx(0.01 * 2.0 * 1.3e-3));
  constant_torque<total_normal_force>{}.evaluate(c, g, ns, r);
  CHECK(r.rolling_i == Approx(0.01 * 0.5 * 1.4e-3));
  constant_torque_liggghts_cdt{}.evaluate(c, g, ns, r);
  CHECK(r.rolling_i == Approx(0.01 * 2.0 * 7.5e-4));
  CHECK(r.rolling_j == Approx(0.01 * 2.0 * 7.5e-4));
}

TEST_CASE("contact_model: a head-on contact has no tangential force or torque", "[contact][model]") {
  const auto p = material::paper_table_1();
  hertz_mindlin_rolling law;
  contact_geometry g;
  g.normal = vec3::UnitX();
  g.overlap = 1e-6;
  g.radius = 7.5e-4;
  g.mass = 1.767e-5;
  g.lever_i = g.lever_j = 1.5e-3;
  double hist[3] = {0, 0, 0};
  const auto r = law.evaluate(p.table.constants(p.glass, p.glass), g, vec3(-0.1, 0, 0), 1e-7, hist);
  CHECK(r.force.y() == 0);
  CHECK(r.force.z() == 0);
  CHECK(r.torque_i.norm() == 0);
  // Approaching: elastic plus damping, more than the elastic part alone.
  CHECK(r.force.x() > hertz_force(3.678e10, 7.5e-4, 1e-6));
  // eq. 5's F_n is the elastic force of eq. 1 (the paper's nomenclature), not the damped one.
  CHECK(r.rolling_i == Approx(0.01 * hertz_force(3.678e10, 7.5e-4, 1e-6) * 1.5e-3));
}
