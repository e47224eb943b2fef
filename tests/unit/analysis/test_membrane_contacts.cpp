// SPDX-License-Identifier: MIT
// Tests of analysis/membrane_contacts.hpp and analysis/force_balance.hpp: selection, sign, balance.
#include <granulartriax/analysis/force_balance.hpp>
#include <granulartriax/analysis/membrane_contacts.hpp>
#include <granulartriax/analysis/membrane_pressure.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace granulartriax;

namespace {

/// Four specimen particles (species 0) inside, four membrane particles (species 2) outside, on
/// the x and y axes about (1, 1).
io::snapshot specimen_and_membrane() {
  io::snapshot s;
  const vec3 c{1, 1, 0};
  const vec3 dirs[] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  for (int k = 0; k < 4; ++k) {
    s.id.push_back(10 + k);
    s.position.push_back(c + 0.9 * dirs[k]);
    s.radius.push_back(0.1);
    s.species.push_back(0);
    s.id.push_back(20 + k);
    s.position.push_back(c + 1.05 * dirs[k]);
    s.radius.push_back(0.05);
    s.species.push_back(2);
  }
  return s;
}

}  // namespace

TEST_CASE("membrane contacts: the force on the membrane whichever body comes first",
          "[analysis][membrane_contacts]") {
  const io::snapshot s = specimen_and_membrane();
  io::contact_dump d;
  auto add = [&](particle_id i, particle_id j, vec3 p, vec3 f) {
    d.id_i.push_back(i);
    d.id_j.push_back(j);
    d.point.push_back(p);
    d.force.push_back(f);
  };
  add(10, 20, {2.0, 1, 0}, {-3, 0, 0});   // on the specimen particle: pushed in by 3 N
  add(21, 11, {1, 2.0, 0}, {0, 5, 0});    // on the membrane particle: pushed out by 5 N
  add(20, 21, {1.7, 1.7, 0}, {1, 1, 0});  // membrane-membrane
  add(10, 11, {1.5, 1.5, 0}, {1, 1, 0});  // specimen-specimen
  add(12, -1, {0.1, 1, 0}, {0, 0, 1});    // a wall
  const auto m = analysis::select_membrane_contacts(d, s, 2);
  REQUIRE(m.size() == 2);
  CHECK(m.membrane_id == std::vector<particle_id>{20, 21});
  CHECK(m.specimen_id == std::vector<particle_id>{10, 11});
  CHECK(m.force[0] == vec3{3, 0, 0});
  CHECK(m.force[1] == vec3{0, 5, 0});
  CHECK(m.membrane_membrane == 1);
  CHECK(m.specimen_specimen == 1);
  CHECK(m.unknown_body == 1);
  CHECK_THROWS_WITH(analysis::select_membrane_contacts(d, s, 7),
                    Catch::Contains("no particle of membrane species 7"));

  const analysis::specimen_axis axis = analysis::axis_of_species(s, 2);
  CHECK(axis.x == Approx(1));
  CHECK(axis.y == Approx(1));
  CHECK(analysis::outermost_species(s) == 2);

  const auto b = analysis::make_radial_force_balance(m.point, m.force, axis, 6.0, 1.5);
  CHECK(b.contact_outward == Approx(8));
  REQUIRE(b.residual());
  CHECK(*b.residual() == Approx(0.5));
  CHECK(*b.relative_residual() == Approx(0.5 / 7.5));
  const auto no_terms = analysis::make_radial_force_balance(m.point, m.force, axis);
  CHECK_FALSE(no_terms.residual());
  const auto no_bonds = analysis::make_radial_force_balance(m.point, m.force, axis, 8.0);
  CHECK(*no_bonds.residual() == Approx(0).margin(1e-12));
}

TEST_CASE("force balance of a membrane under a uniform pressure", "[analysis][force_balance]") {
  // Contacts carrying P dA radially: the outward sum is P 2 pi R H, which a confinement of the
  // paper's eq. 6 (F_c = P 2 pi r0 h0) balances exactly.
  constexpr real pi = std::numbers::pi_v<real>;
  const real R = 0.035, H = 0.08, P = 100e3;
  const int nt = 96, nz = 40;
  std::vector<vec3> point, force;
  for (int b = 0; b < nz; ++b)
    for (int a = 0; a < nt; ++a) {
      const real t = (a + 0.5) * 2 * pi / nt, z = (b + 0.5) * H / nz;
      const vec3 er{std::cos(t), std::sin(t), 0};
      point.push_back(R * er + vec3{0, 0, z});
      force.push_back(P * R * (2 * pi / nt) * (H / nz) * er + vec3{0, 0, 0.3});  // axial part ignored
    }
  const auto b = analysis::make_radial_force_balance(point, force, {}, P * 2 * pi * R * H);
  CHECK(b.contact_outward == Approx(P * 2 * pi * R * H).epsilon(1e-12));
  CHECK(*b.relative_residual() == Approx(0).margin(1e-12));
  CHECK_THROWS_AS(analysis::radial_outward_sum(point, std::vector<vec3>{}, {}), config_error);
}

TEST_CASE("specimen_axis: cylindrical coordinates", "[analysis][specimen_axis]") {
  const analysis::specimen_axis a{1, -1};
  CHECK(a.radius(vec3{4, 3, 7}) == Approx(5));
  CHECK(a.azimuth(vec3{2, -1, 0}) == Approx(0).margin(1e-15));
  CHECK(a.azimuth(vec3{1, 0, 0}) == Approx(std::numbers::pi / 2));
  CHECK(a.azimuth(vec3{1, -2, 0}) == Approx(3 * std::numbers::pi / 2));
  CHECK(a.radial_unit(vec3{1, 2, 5}) == vec3{0, 1, 0});
  CHECK(a.radial_unit(vec3{1, -1, 5}) == vec3::Zero());
}
