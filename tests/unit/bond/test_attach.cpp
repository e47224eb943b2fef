// SPDX-License-Identifier: MIT
// bond::attach and the bond kernel inside a simulation: oscillation period and damping, balance
// of momentum, bonds acting beside contacts, survival of re-sorts, thread independence.
#include <granulartriax/bond/bond.hpp>
#include <granulartriax/contact/normal/hertz.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace granulartriax;
using Catch::Matchers::Contains;

namespace {

constexpr double r_m = 0.5e-3;

/// The mass of one of the paper's membrane particles [kg].
double membrane_mass() { return 1100 * 4.0 / 3.0 * std::numbers::pi * r_m * r_m * r_m; }

/// A triangular patch of nx x ny particles of radius 0.4 mm on a 1 mm lattice in the plane z = 0:
/// neighbours 0.2 mm apart, so bonds (formation factor 1.5) act without contacts.
std::vector<storage::particle_init> patch(int nx, int ny, material::material_id m, unsigned seed,
                                          double speed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<storage::particle_init> out;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      out.push_back({.position = vec3((x + 0.5 * (y % 2)) * 1e-3, y * std::sqrt(3.0) / 2 * 1e-3, 0),
                     .radius = 0.4e-3,
                     .material = m,
                     .groups = storage::group_membrane,
                     .velocity = speed * vec3(g(rng), g(rng), g(rng)),
                     .angular_velocity = speed / 4e-4 * vec3(g(rng), g(rng), g(rng))});
  return out;
}

struct momenta {
  vec3 linear = vec3::Zero(), angular = vec3::Zero();
};
momenta momenta_of(const storage::particle_store& s) {
  momenta p;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double m = s.mass(k);
    p.linear += m * s.velocity(k);
    p.angular += m * s.position(k).cross(s.velocity(k)) + s.angular_velocity(k) / s.inv_inertia[k];
  }
  return p;
}

}  // namespace

TEST_CASE("attach: two bonded particles oscillate with omega = sqrt(k_n / mu)", "[bond][attach]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  // 1.2 mm apart at rest (no contact), released stretched by 10 um.
  const double rest = 1.2e-3, stretch = 1e-5;
  sim.add_particle({.position = vec3(0, 0, 0), .radius = r_m, .material = p.membrane});
  sim.add_particle({.position = vec3(rest, 0, 0), .radius = r_m, .material = p.membrane});
  bond::bond_list bonds;
  bonds.add(sim.particles(), 0, 1, rest);
  sim.particles().position.x[1] += stretch;
  bond::attach(sim, bonds, bond::linear_bond{.normal_stiffness = 300});
  const double omega = std::sqrt(300 / (membrane_mass() / 2));
  const double period = 2 * std::numbers::pi / omega;
  // Time the upward zero crossings of the stretch over 10 periods.
  std::vector<double> crossings;
  double previous = stretch;
  while (sim.time() < 10.2 * period) {
    sim.step();
    const double now = sim.particles().position.x[1] - sim.particles().position.x[0] - rest;
    if (previous < 0 && now >= 0) crossings.push_back(sim.time() - sim.time_step() * now / (now - previous));
    previous = now;
  }
  REQUIRE(crossings.size() >= 10);
  const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  CHECK(measured == Approx(period).epsilon(1e-3));
  // Undamped: the amplitude stays (velocity Verlet conserves the energy of a linear spring).
  const auto rows = bond::list_bonds(sim.particles(), bonds);
  const double v = sim.particles().velocity.x[1] - sim.particles().velocity.x[0];
  const double x = rows[0].length - rest;
  const double amplitude = std::sqrt(x * x + v * v / (omega * omega));
  CHECK(amplitude == Approx(stretch).epsilon(2e-3));
  // The listing reports the bond's force: k_n (d - d0) of tension (within the step's motion).
  CHECK(rows[0].normal_force == Approx(300 * x).margin(300 * stretch * 0.05));
}

TEST_CASE("attach: the normal damping decays the oscillation at the rate eta / (2 mu)", "[bond][attach]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  const double rest = 1.2e-3, stretch = 1e-5, mu = membrane_mass() / 2;
  const double eta = 0.1 * 2 * std::sqrt(300 * mu);  // 10 % of critical
  sim.add_particle({.position = vec3(0, 0, 0), .radius = r_m, .material = p.membrane});
  sim.add_particle({.position = vec3(rest + stretch, 0, 0), .radius = r_m, .material = p.membrane});
  bond::bond_list bonds;
  bonds.add(sim.particles(), 0, 1, rest);
  bond::attach(sim, bonds, bond::linear_bond{.normal_stiffness = 300, .normal_damping = eta});
  const double omega0 = std::sqrt(300 / mu), zeta = eta / (2 * std::sqrt(300 * mu));
  const double omega_d = omega0 * std::sqrt(1 - zeta * zeta);
  const double t_end = 3 * 2 * std::numbers::pi / omega_d;
  sim.run(static_cast<std::size_t>(std::round(t_end / sim.time_step())));
  const double x = sim.particles().position.x[1] - sim.particles().position.x[0] - rest;
  const double v = sim.particles().velocity.x[1] - sim.particles().velocity.x[0];
  // x(t) = A e^{-zeta w0 t} (cos wd t + zeta w0 / wd sin wd t) for a release from rest.
  const double t = sim.time();
  const double expected = stretch * std::exp(-zeta * omega0 * t) *
                          (std::cos(omega_d * t) + zeta * omega0 / omega_d * std::sin(omega_d * t));
  CHECK(x == Approx(expected).epsilon(0.01));
  CHECK(std::abs(v) < 0.05 * stretch * omega0);
}

TEST_CASE("attach: bonds act in addition to the contact law between bonded particles", "[bond][attach]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  // Bonded at contact (rest length 2 r_m), then pressed together by 2 um.
  sim.add_particle({.position = vec3(0, 0, 0), .radius = r_m, .material = p.membrane});
  sim.add_particle({.position = vec3(2 * r_m, 0, 0), .radius = r_m, .material = p.membrane});
  bond::bond_list bonds;
  bonds.add(sim.particles(), 0, 1);
  const double delta = 2e-6;
  sim.particles().position.x[1] -= delta;
  bond::attach(sim, bonds, bond::linear_bond{});
  sim.prepare();
  const auto& c = p.table.constants(p.membrane, p.membrane);
  const double hertz = contact::hertz_force(c.effective_youngs, r_m / 2, delta);
  // Particle 1 is pushed along +x by both the compressed bond and the Hertz contact.
  CHECK(sim.particles().force.x[1] == Approx(300 * delta + hertz).epsilon(1e-9));
  CHECK(sim.particles().force.x[0] == Approx(-(300 * delta + hertz)).epsilon(1e-9));
  CHECK(sim.pair_stats().contacts == 1);
}

TEST_CASE("attach: bonds conserve linear and angular momentum (spins included)", "[bond][attach]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  for (const auto& x : patch(12, 10, p.membrane, 3, 0.02)) sim.add_particle(x);
  bond::bond_list bonds;
  bonds.form_within(sim.particles(), 1.5, storage::group_membrane);
  CHECK(bonds.size() == 10 * 11 + 9 * 23);  // rows (n - 1) + (rows - 1)(2 n - 1)
  bond::attach(sim, bonds, bond::linear_bond{.normal_damping = 1e-3, .tangential_damping = 1e-3});
  const momenta before = momenta_of(sim.particles());
  sim.run(2000);
  CHECK(sim.pair_stats().contacts == 0);
  const momenta after = momenta_of(sim.particles());
  const double scale_p = 120 * membrane_mass() * 0.02, scale_l = scale_p * 0.01;
  CHECK((after.linear - before.linear).norm() < 1e-12 * scale_p);
  CHECK((after.angular - before.angular).norm() < 1e-9 * scale_l);
  // The motion was not trivial: the bonds are loaded.
  double most = 0;
  for (const auto& row : bond::list_bonds(sim.particles(), bonds)) most = std::max(most, row.force.norm());
  CHECK(most > 1e-6);
}

TEST_CASE("attach: bonds survive the simulation's re-sorts (same motion as without re-sorting)",
          "[bond][attach][permute]") {
  auto p = material::paper_table_1();
  auto run = [&](std::size_t resort_interval) {
    simulation::simulation<> sim(
        p.table, {.time_step = 1e-6, .gravity = vec3::Zero(), .resort_interval = resort_interval});
    auto parts = patch(10, 8, p.membrane, 5, 0.02);
    // Inserted in a scrambled order, drifting at 1 m/s: rebuilds every few dozen steps.
    std::shuffle(parts.begin(), parts.end(), std::mt19937(2));
    for (auto& x : parts) {
      x.velocity += vec3(1, 0.5, 0);
      sim.add_particle(x);
    }
    bond::bond_list bonds;
    bonds.form_within(sim.particles(), 1.5, storage::group_membrane);
    bond::attach(sim, bonds, bond::linear_bond{});
    const std::vector<particle_id> order(sim.particles().id.begin(), sim.particles().id.end());
    sim.run(1500);
    const std::vector<particle_id> now(sim.particles().id.begin(), sim.particles().id.end());
    std::vector<vec3> by_id(sim.particles().size());
    for (std::size_t k = 0; k < sim.particles().size(); ++k)
      by_id[sim.particles().id[k]] = sim.particles().position(k);
    CHECK_NOTHROW(bonds.check(sim.particles()));
    return std::make_tuple(by_id, order != now, sim.neighbours().rebuilds(),
                           bond::list_bonds(sim.particles(), bonds));
  };
  const auto [still, unsorted, rebuilds0, rows0] = run(0);
  const auto [moved, sorted, rebuilds1, rows1] = run(1);
  CHECK_FALSE(unsorted);
  CHECK(sorted);  // the store really was re-sorted
  CHECK(rebuilds1 >= 10);
  for (std::size_t k = 0; k < still.size(); ++k) CHECK((still[k] - moved[k]).norm() < 1e-15);
  REQUIRE(rows0.size() == rows1.size());
  for (std::size_t k = 0; k < rows0.size(); ++k) {
    CHECK(rows0[k].id_i == rows1[k].id_i);
    CHECK(rows0[k].force == rows1[k].force);
  }
}

TEST_CASE("bond_forces: results are bitwise the same on one and on two threads", "[bond][kernel][threads]") {
  auto p = material::paper_table_1();
  storage::particle_store base;
  for (const auto& x : patch(70, 60, p.membrane, 9, 0.05)) base.add(x, p.table);
  bond::bond_list bonds;
  bonds.form_within(base, 1.5, storage::group_membrane);
  REQUIRE(bonds.size() >= bond::bond_forces<bond::linear_bond>::parallel_threshold);
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1e-5);
  for (std::size_t k = 0; k < base.size(); ++k) base.position.add(k, vec3(g(rng), g(rng), g(rng)));
  auto evaluate = [&](int threads) {
    storage::particle_store s = base;
    bond::bond_list b = bonds;
    bond::bond_forces<bond::linear_bond> kernel(
        bond::linear_bond{.normal_damping = 1e-3, .tangential_damping = 1e-3});
    for (int step = 0; step < 3; ++step) {
      s.force.fill_zero();
      s.torque.fill_zero();
      kernel.apply(s, b, 1e-6, threads);
    }
    return std::make_pair(s, b);
  };
  const auto [s1, b1] = evaluate(1);
  const auto [s2, b2] = evaluate(2);
  for (std::size_t k = 0; k < s1.size(); ++k) {
    CHECK(s1.force(k) == s2.force(k));
    CHECK(s1.torque(k) == s2.torque(k));
  }
  for (std::size_t k = 0; k < b1.size(); ++k) CHECK(b1.spring(k) == b2.spring(k));
  // Newton's third law over the whole lattice.
  vec3 total = vec3::Zero();
  for (std::size_t k = 0; k < s1.size(); ++k) total += s1.force(k);
  CHECK(total.norm() < 1e-14);
}

TEST_CASE("attach: an invalid law or a stale list is refused", "[bond][attach][errors]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  for (const auto& x : patch(4, 3, p.membrane, 1, 0)) sim.add_particle(x);
  bond::bond_list bonds;
  bonds.form_within(sim.particles(), 1.5, storage::group_membrane);
  CHECK_THROWS_WITH(bond::attach(sim, bonds, bond::linear_bond{.normal_stiffness = -1}),
                    Contains("normal_stiffness"));
  CHECK_THROWS_WITH(bond::attach(sim, bonds, bond::linear_bond{.tangential_damping = -1}),
                    Contains("tangential_damping"));
  std::vector<index_t> reversed(sim.particles().size());
  for (std::size_t k = 0; k < reversed.size(); ++k)
    reversed[k] = static_cast<index_t>(reversed.size() - 1 - k);
  std::vector<unsigned char> scratch;
  sim.particles().permute(reversed, scratch);  // behind the list's back
  CHECK_THROWS_WITH(bond::attach(sim, bonds, bond::linear_bond{}), Contains("rebind"));
  bonds.rebind(sim.particles());
  CHECK_NOTHROW(bond::attach(sim, bonds, bond::linear_bond{}));
}
