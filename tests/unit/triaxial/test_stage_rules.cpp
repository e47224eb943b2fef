// SPDX-License-Identifier: MIT
// The stage rules of the triaxial protocol against hand computation: the shear schedule's step
// counts and snapshot order, the confine stage's equilibrium test and its error, the axial servo.
#include <granulartriax/core/error.hpp>
#include <granulartriax/triaxial/confine_stage.hpp>
#include <granulartriax/triaxial/shear_schedule.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace granulartriax;
using triaxial::axial_control;

TEST_CASE("shear_schedule stops 2 steps short of the end and of the next snapshot") {
  // v dt = 1e-3 m/s x 1e-6 s = 1e-9 m a step (exact in the ratios below to well under a step).
  const triaxial::shear_schedule s(1e-3, 1e-6, 1e-5, {4e-6, 2e-6});
  // End at 1e-5 - 0.5e-9: floor(9999.5) - 2 = 9997 steps; the first snapshot (2e-6, sorted first)
  // at 2e-6 - 0.25e-9: floor(1999.75) - 2 = 1997.
  CHECK(s.steps_before_event(0, 2) == 9997);
  CHECK(s.steps_before_event(0, 0) == 1997);
  CHECK(s.steps_before_event(3e-6, 1) == 997);  // floor(999.75) - 2 before 4e-6
  // Less than 3 steps left: one at a time.
  CHECK(s.steps_before_event(1e-5 - 2e-9, 2) == 1);
  CHECK_FALSE(s.at_end(1e-5 - 0.6e-9));
  CHECK(s.at_end(1e-5 - 0.4e-9));
}

TEST_CASE("shear_schedule writes the snapshots in stroke order, each once") {
  const triaxial::shear_schedule s(1e-3, 1e-6, 1e-5, {4e-6, 2e-6, 1e-5});
  std::vector<real> written;
  std::size_t next = 0;
  const auto write = [&](real stroke) { written.push_back(stroke); };
  s.write_due(1.5e-6, next, write);
  CHECK(written.empty());
  s.write_due(2e-6 - 0.2e-9, next, write);  // within a quarter step of 2e-6
  REQUIRE(written == std::vector<real>{2e-6});
  s.write_due(5e-6, next, write);
  s.write_due(5e-6, next, write);
  REQUIRE(written == std::vector<real>{2e-6, 4e-6});
  s.write_rest(next, write);
  CHECK(written == std::vector<real>{2e-6, 4e-6, 1e-5});
  CHECK(next == 3);
}

TEST_CASE(
    "confine_equilibrium: balanced, the axial stress at P under the servo, else an error past the limit") {
  const triaxial::confine_equilibrium c{.pressure = 1e5,
                                        .equilibrium_ratio = 0.01,
                                        .axial_tolerance = 0.02,
                                        .max_hold_time = 2,
                                        .axial = axial_control::isotropic};
  const real area = 1e-3;  // m^2: P A = 100 N
  triaxial::record_row r;
  r.unbalanced_force_ratio = 0.005;
  r.top_force = 101;  // 1 % above P A
  CHECK(c.axial_error(r, area) == Approx(0.01));
  CHECK(c.reached(r, area, true, 0, 1, "t"));
  CHECK_FALSE(c.reached(r, area, false, 0, 1, "t"));  // the policy not yet holding P
  r.top_force = 103;                                  // 3 % off P
  CHECK_FALSE(c.reached(r, area, true, 0, 1, "t"));
  auto fixed = c;
  fixed.axial = axial_control::fixed;  // the platen fixed: the axial stress is not asked for
  CHECK(fixed.reached(r, area, true, 0, 1, "t"));
  r.unbalanced_force_ratio = 0.02;
  CHECK_FALSE(fixed.reached(r, area, true, 1, 1, "t"));  // at the limit, not past it
  try {
    (void)fixed.reached(r, area, true, 1.5, 1, "the test");
    FAIL("no convergence_error past the limit");
  } catch (const convergence_error& e) {
    const std::string what = e.what();
    CHECK(what.find("the test") != std::string::npos);
    CHECK(what.find("equilibrium_ratio") != std::string::npos);
    CHECK(what.find("3.0") != std::string::npos);  // the axial error, 3 %
  }
}

TEST_CASE("axial_servo_speed is proportional inside the band and saturates outside it") {
  CHECK(triaxial::axial_servo_speed(105, 100, 10, 2e-3) == Approx(1e-3));  // half the band: half speed
  CHECK(triaxial::axial_servo_speed(95, 100, 10, 2e-3) == Approx(-1e-3));
  CHECK(triaxial::axial_servo_speed(1e6, 100, 10, 2e-3) == 2e-3);
  CHECK(triaxial::axial_servo_speed(-1e6, 100, 10, 2e-3) == -2e-3);
  CHECK(triaxial::axial_servo_speed(100, 100, 10, 2e-3) == 0);
}
