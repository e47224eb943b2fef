// SPDX-License-Identifier: MIT
// The confinement policies as the triaxial protocol meets them: each owns its state (a copy does
// not alias it), its checkpoint state goes through save/load, and install(sim, frame) sets it up
// from the specimen as the protocol asks (P on the specimen's surface).
#include <granulartriax/confinement/confinement.hpp>
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;

namespace {

/// `value` as the one real a built-in policy saves.
std::string one_real(real value) {
  binary_writer w;
  w.put<real>(value);
  return w.take();
}

/// A ring of free membrane particles at radius R about the z axis, between two platens 20 mm apart.
simulation::simulation<> ring(double radius, int n) {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 2e-6, .gravity = vec3::Zero()});
  for (int j = 0; j < n; ++j) {
    const double a = 2 * std::numbers::pi * j / n;
    sim.add_particle({.position = vec3(radius * std::cos(a), radius * std::sin(a), 0.01),
                      .radius = 5e-4,
                      .material = p.membrane,
                      .groups = storage::group_membrane});
  }
  sim.add_plane(
      {.name = "bottom", .point = vec3::Zero(), .normal = vec3::UnitZ(), .material = p.loading_plate});
  sim.add_plane(
      {.name = "top", .point = vec3(0, 0, 0.02), .normal = -vec3::UnitZ(), .material = p.loading_plate});
  return sim;
}

}  // namespace

TEST_CASE("servo_cylinder: the measured pressure is its own state, through save and load", "[confinement]") {
  confinement::servo_cylinder a;
  // The reader views its bytes: they must outlive it.
  const std::string first = one_real(12.5e3), second = one_real(7e3);
  binary_reader r(first, "test");
  a.load(r);
  CHECK(a.measured_pressure() == 12.5e3);
  const confinement::servo_cylinder copy = a;  // a value, not a handle on shared state
  binary_reader r2(second, "test");
  a.load(r2);
  CHECK(copy.measured_pressure() == 12.5e3);
  CHECK(a.measured_pressure() == 7e3);
  binary_writer w;
  a.save(w);
  CHECK(w.take() == one_real(7e3));
}

TEST_CASE("radial_body_force and follower_pressure: a placeholder 0 keeps the checkpoint layout",
          "[confinement]") {
  binary_writer w1, w2;
  confinement::radial_body_force().save(w1);
  confinement::follower_pressure().save(w2);
  CHECK(w1.take() == one_real(0));
  CHECK(w2.take() == one_real(0));
}

TEST_CASE("radial_body_force: install(sim, frame) loads the specimen's surface, R_c - r_m", "[confinement]") {
  const double rc = 0.0105, rm = 5e-4, h0 = 0.02, pressure = 50e3;
  auto sim = ring(rc, 40);
  confinement::radial_body_force c;
  c.install(sim, {.pressure = pressure,
                  .ramp = {-2, 1},
                  .membrane_radius = rc,
                  .particle_radius = rm,
                  .initial_height = h0});
  // F_c = P 2 pi (R_c - r_m) h0 (eq. 6 on the specimen's surface), shared among the 40 particles.
  CHECK(c.total_force() == Approx(pressure * 2 * std::numbers::pi * (rc - rm) * h0).epsilon(1e-14));
  CHECK(c.radial_inward_force(sim) == Approx(c.total_force()).epsilon(1e-12));
  CHECK(c.holds_pressure(sim, 0.0));
  CHECK(c.applied_pressure(sim) == pressure);
}

TEST_CASE("radial_body_force: pressure_surface::centres loads R_c, eq. 6 with the literal r_s^init",
          "[confinement]") {
  const double rc = 0.0105, rm = 5e-4, h0 = 0.02, pressure = 50e3;
  const confinement::confinement_frame frame{.pressure = pressure,
                                             .ramp = {-2, 1},
                                             .membrane_radius = rc,
                                             .particle_radius = rm,
                                             .initial_height = h0,
                                             .surface = confinement::pressure_surface::centres};
  CHECK(frame.loaded_radius() == rc);
  auto sim = ring(rc, 40);
  confinement::radial_body_force c;
  c.install(sim, frame);
  // F_c = P 2 pi r_s^init h0 with r_s^init the centres' radius: (R_c / (R_c - r_m)) times the
  // specimen's surface load, 5 % more here.
  CHECK(c.total_force() == Approx(pressure * 2 * std::numbers::pi * rc * h0).epsilon(1e-14));
  CHECK(c.radial_inward_force(sim) == Approx(c.total_force()).epsilon(1e-12));
  confinement::radial_body_force on_specimen;
  auto sim2 = ring(rc, 40);
  on_specimen.install(sim2, {.pressure = pressure,
                             .ramp = {-2, 1},
                             .membrane_radius = rc,
                             .particle_radius = rm,
                             .initial_height = h0});
  CHECK(c.total_force() / on_specimen.total_force() == Approx(rc / (rc - rm)).epsilon(1e-14));
}
