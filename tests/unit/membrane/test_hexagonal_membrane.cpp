// SPDX-License-Identifier: MIT
// hexagonal_membrane: the paper's cylinder lattice, its six-neighbour bonds, the end rings, and
// the checks against the specimen.
#include <granulartriax/bond/bond.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/membrane/membrane.hpp>
#include <granulartriax/simulation/simulation.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

using namespace granulartriax;
using Catch::Matchers::Contains;

namespace {

/// The paper's specimen: 38 mm across, 76 mm high, platens at z = 0 and z = 76 mm; the end rings
/// rest on the platens, so their centres lie r_m inside.
membrane::hexagonal_membrane_params paper_membrane(material::material_id m) {
  return {.radius = 19e-3 + 0.5e-3,
          .z_bottom = 0.5e-3,
          .z_top = 76e-3 - 0.5e-3,
          .particle_radius = 0.5e-3,
          .material = m};
}

/// A store holding the membrane's particles, in the builder's order (ring by ring).
storage::particle_store store_of(const membrane::hexagonal_membrane& b, const material::material_table& t) {
  storage::particle_store s;
  for (const auto& p : b.particles()) s.add(p, t);
  return s;
}

}  // namespace

TEST_CASE("hexagonal_membrane: the paper's membrane, in numbers", "[membrane][hexagonal]") {
  auto p = material::paper_table_1();
  const membrane::hexagonal_membrane m(paper_membrane(p.membrane));
  const auto& l = m.layout();
  // 2 pi 19.5 mm / 1 mm = 122.5: 122 particles per ring are the most whose centres stay >= 1 mm
  // apart (123 would overlap by 4 um).
  CHECK(l.per_ring == 122);
  CHECK(l.spacing == Approx(2 * 19.5e-3 * std::sin(std::numbers::pi / 122)));
  CHECK(l.spacing >= 1e-3);
  CHECK(2 * 19.5e-3 * std::sin(std::numbers::pi / 123) < 1e-3);
  CHECK(l.arc_spacing == Approx(2 * std::numbers::pi * 19.5e-3 / 122));
  // 75 mm between the end rings; sqrt(3)/2 x 1.00417 mm = 0.86964 mm fits 86.2 times: 86 pitches.
  CHECK(l.rings == 87);
  CHECK(l.pitch == Approx(75e-3 / 86));
  CHECK(l.pitch >= std::sqrt(3.0) / 2 * l.spacing);
  CHECK(l.diagonal_spacing >= 1e-3);
  CHECK(l.rest_overlap == 0);
  CHECK(l.particles == 122 * 87);
  CHECK(l.bonds == 122 * (3 * 87 - 2));
  const auto ps = m.particles();
  REQUIRE(ps.size() == l.particles);
  for (const auto& q : ps) {
    CHECK(std::hypot(q.position.x(), q.position.y()) == Approx(19.5e-3).epsilon(1e-12));
    CHECK(q.radius == 0.5e-3);
    CHECK(q.material == p.membrane);
    CHECK((q.groups & storage::group_membrane));
  }
  CHECK(ps.front().position.z() == 0.5e-3);
  CHECK(ps.back().position.z() == Approx(75.5e-3));
}

TEST_CASE("hexagonal_membrane: spacing_rule::nearest picks the arc spacing nearest 2 r_m",
          "[membrane][hexagonal]") {
  auto p = material::paper_table_1();
  auto q = paper_membrane(p.membrane);
  q.spacing = membrane::spacing_rule::nearest;
  const membrane::hexagonal_membrane m(q);
  const auto& l = m.layout();
  CHECK(l.per_ring == 123);
  CHECK(std::abs(l.arc_spacing - 1e-3) < std::abs(2 * std::numbers::pi * 19.5e-3 / 122 - 1e-3));
  // sqrt(3)/2 x 0.99601 mm = 0.86257 mm: 75 mm hold 86.95 of them, so 87 pitches, squeezed.
  CHECK(l.rings == 88);
  CHECK(l.pitch == Approx(75e-3 / 87));
  CHECK(l.particles == 123 * 88);
  CHECK(l.bonds == 123 * (3 * 88 - 2));
  CHECK(l.rest_overlap > 0);
  CHECK(l.rest_overlap < 0.01);  // under 5 um of overlap at rest, far below max_initial_overlap
  const auto s = store_of(m, p.table);
  bond::bond_list b;
  CHECK(b.form_within(s, 1.5, 0, static_cast<index_t>(s.size())) == l.bonds);
  for (std::size_t k = 0; k < b.size(); ++k) CHECK(b.rest_length(k) >= 1e-3 * (1 - 0.01 * 0.5));
}

TEST_CASE("hexagonal_membrane: every inner particle is bonded to exactly its six immediate neighbours",
          "[membrane][hexagonal][bonds]") {
  auto p = material::paper_table_1();
  const membrane::hexagonal_membrane m(paper_membrane(p.membrane));
  const auto& l = m.layout();
  const auto s = store_of(m, p.table);
  bond::bond_list b;
  CHECK(b.form_within(s, m.bond_formation_factor(), 0, static_cast<index_t>(s.size())) == l.bonds);
  const std::size_t n = l.per_ring;
  // Particle (ring k, index j) sits in slot k n + j; odd rings are turned by half a spacing, so
  // the neighbours in rings k +- 1 are j and j + 1 (k odd) or j - 1 and j (k even), modulo n.
  auto slot = [&](std::size_t k, std::ptrdiff_t j) {
    const auto jn =
        static_cast<std::size_t>((j % static_cast<std::ptrdiff_t>(n) + static_cast<std::ptrdiff_t>(n)) %
                                 static_cast<std::ptrdiff_t>(n));
    return static_cast<index_t>(k * n + jn);
  };
  std::vector<std::set<index_t>> partners(s.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    partners[b.i(k)].insert(b.j(k));
    partners[b.j(k)].insert(b.i(k));
  }
  std::size_t checked = 0;
  for (std::size_t k = 0; k < l.rings; ++k)
    for (std::size_t j = 0; j < n; ++j) {
      const auto jj = static_cast<std::ptrdiff_t>(j);
      std::set<index_t> expected = {slot(k, jj - 1), slot(k, jj + 1)};
      const std::ptrdiff_t lo = (k % 2 == 1) ? jj : jj - 1;
      for (std::size_t other : {k - 1, k + 1})
        if (other < l.rings) {  // k - 1 wraps to a huge value for k = 0
          expected.insert(slot(other, lo));
          expected.insert(slot(other, lo + 1));
        }
      const index_t me = slot(k, jj);
      INFO("ring " << k << ", particle " << j);
      CHECK(partners[me] == expected);
      CHECK(partners[me].size() == (k == 0 || k + 1 == l.rings ? 4u : 6u));
      ++checked;
    }
  CHECK(checked == l.particles);
  // Every bond joins first neighbours (about one spacing apart), the seam included.
  for (std::size_t k = 0; k < b.size(); ++k) CHECK(b.rest_length(k) == Approx(1e-3).epsilon(0.01));
  CHECK(b.contains(s.id[slot(5, 0)], s.id[slot(5, -1)]));
}

TEST_CASE("hexagonal_membrane: the end rings are clamped (fixed) and flagged for their platens",
          "[membrane][hexagonal][rings]") {
  auto p = material::paper_table_1();
  const membrane::hexagonal_membrane m(paper_membrane(p.membrane));
  const auto ps = m.particles();
  std::size_t bottom = 0, top = 0, free = 0;
  for (const auto& q : ps) {
    if (q.groups & storage::group_bottom_ring) {
      ++bottom;
      CHECK(q.position.z() == 0.5e-3);
      CHECK((q.groups & storage::group_fixed));
    } else if (q.groups & storage::group_top_ring) {
      ++top;
      CHECK(q.position.z() == Approx(75.5e-3));
      CHECK((q.groups & storage::group_fixed));
    } else {
      ++free;
      CHECK_FALSE((q.groups & storage::group_fixed));
    }
  }
  CHECK(bottom == 122);
  CHECK(top == 122);
  CHECK(free == 122 * 85);
}

TEST_CASE("hexagonal_membrane: any particle radius and a small cylinder", "[membrane][hexagonal]") {
  auto p = material::paper_table_1();
  for (const auto rule : {membrane::spacing_rule::no_overlap, membrane::spacing_rule::nearest})
    for (double r : {0.2e-3, 0.35e-3, 1e-3}) {
      const membrane::hexagonal_membrane m({.radius = 6e-3,
                                            .z_bottom = -2e-3,
                                            .z_top = 9e-3,
                                            .particle_radius = r,
                                            .centre_x = 1e-3,
                                            .centre_y = -2e-3,
                                            .material = p.membrane,
                                            .spacing = rule});
      const auto& l = m.layout();
      INFO("r_m = " << r << (rule == membrane::spacing_rule::nearest ? ", nearest" : ", no overlap"));
      const double circumference = 2 * std::numbers::pi * 6e-3, n = static_cast<double>(l.per_ring);
      if (rule == membrane::spacing_rule::nearest) {
        // No other count brings the arc spacing closer to 2 r_m.
        CHECK(std::abs(l.arc_spacing - 2 * r) <= std::abs(circumference / (n - 1) - 2 * r));
        CHECK(std::abs(l.arc_spacing - 2 * r) <= std::abs(circumference / (n + 1) - 2 * r));
      } else {
        // The most particles whose centres stay 2 r_m apart, in the ring and between rings.
        CHECK(l.spacing >= 2 * r);
        CHECK(2 * 6e-3 * std::sin(std::numbers::pi / (n + 1)) < 2 * r);
        CHECK(l.diagonal_spacing >= 2 * r);
        CHECK(l.rest_overlap == 0);
      }
      const auto s = store_of(m, p.table);
      bond::bond_list b;
      CHECK(b.form_within(s, 1.5, 0, static_cast<index_t>(s.size())) == l.bonds);
      const auto count = b.bonds_per_particle(s.size());
      for (std::size_t k = l.per_ring; k + l.per_ring < s.size(); ++k) CHECK(count[k] == 6);
      for (const auto& q : m.particles())
        CHECK(std::hypot(q.position.x() - 1e-3, q.position.y() + 2e-3) == Approx(6e-3));
    }
}

TEST_CASE("hexagonal_membrane: bad parameters are refused by name", "[membrane][hexagonal][errors]") {
  auto p = material::paper_table_1();
  auto q = paper_membrane(p.membrane);
  auto with = [&](auto change) {
    auto c = q;
    change(c);
    return membrane::hexagonal_membrane(c);
  };
  CHECK_THROWS_WITH(with([](auto& c) { c.radius = 0; }), Contains("radius"));
  CHECK_THROWS_WITH(with([](auto& c) { c.radius = 0.9e-3; }), Contains("radius") && Contains("too small"));
  CHECK_THROWS_WITH(with([](auto& c) { c.particle_radius = -1; }), Contains("particle_radius"));
  CHECK_THROWS_WITH(with([](auto& c) { c.z_top = c.z_bottom; }), Contains("z_top"));
  CHECK_THROWS_WITH(with([](auto& c) { c.z_top = c.z_bottom + 0.3e-3; }), Contains("ring pitch"));
  CHECK_THROWS_WITH(with([](auto& c) { c.bond_formation_factor = 0; }), Contains("bond_formation_factor"));
  CHECK_THROWS_AS(with([](auto& c) { c.centre_x = NAN; }), config_error);
}

TEST_CASE("membrane::build: a bond formation factor that misses or over-reaches is refused",
          "[membrane][build][errors]") {
  auto p = material::paper_table_1();
  for (double factor : {0.9, 1.8}) {
    auto q = paper_membrane(p.membrane);
    q.bond_formation_factor = factor;
    const membrane::hexagonal_membrane m(q);
    simulation::simulation<> sim(p.table, {.time_step = 1e-6});
    bond::bond_list b;
    CHECK_THROWS_WITH(membrane::build(sim, m, b), Contains("bond_formation_factor"));
    CHECK(sim.particles().size() == 0);  // nothing was added
    CHECK(b.empty());
  }
}

TEST_CASE("membrane::build: the membrane must enclose the specimen and be fine enough for it",
          "[membrane][build][errors]") {
  auto p = material::paper_table_1();
  auto specimen = [&](simulation::simulation<>& sim, double grain_radius, double outer) {
    // Grains whose outer surface reaches `outer` from the axis.
    sim.add_particle({.position = vec3(outer - grain_radius, 0, 0.01),
                      .radius = grain_radius,
                      .material = p.glass,
                      .groups = storage::group_glass});
    sim.add_particle({.position = vec3(0, 0, 0.02),
                      .radius = 2.5e-3,
                      .material = p.glass,
                      .groups = storage::group_glass});
  };
  const membrane::hexagonal_membrane m(paper_membrane(p.membrane));
  {
    simulation::simulation<> sim(p.table, {.time_step = 1e-7});
    specimen(sim, 1.5e-3, 19e-3);  // the paper's 3 mm beads, touching the 38 mm mould
    bond::bond_list b;
    const auto r = membrane::build(sim, m, b);
    CHECK(r.particles() == m.layout().particles);
    CHECK(r.first == 2);
    CHECK(r.bonds == m.layout().bonds);
    CHECK(b.size() == r.bonds);
    CHECK_NOTHROW(b.check(sim.particles()));
  }
  {
    simulation::simulation<> sim(p.table, {.time_step = 1e-7});
    specimen(sim, 1.5e-3, 19.2e-3);  // a bead bulges 0.2 mm beyond the membrane's inner surface
    bond::bond_list b;
    CHECK_THROWS_WITH(membrane::build(sim, m, b),
                      Contains("radius") && Contains("enclose") && Contains("0.019700"));
    CHECK(sim.particles().size() == 2);
  }
  {
    simulation::simulation<> sim(p.table, {.time_step = 1e-7});
    specimen(sim, 1.4e-3, 19e-3);  // grains of 1.4 mm: r_m = 0.5 mm is more than a third
    bond::bond_list b;
    CHECK_THROWS_WITH(membrane::build(sim, m, b), Contains("particle_radius") && Contains("third"));
  }
  // Checked directly, with the specimen's extent given.
  CHECK_NOTHROW(m.check_specimen(
      membrane::specimen_extent{.particles = 10, .outer_radius = 19e-3, .smallest_radius = 1.5e-3}));
  CHECK_THROWS_AS(m.check_specimen(membrane::specimen_extent{
                      .particles = 10, .outer_radius = 19.1e-3, .smallest_radius = 1.5e-3}),
                  config_error);
}

TEST_CASE("tie_rings_to_platens: the rings move with their platens, the membrane in between follows",
          "[membrane][rings]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6, .gravity = vec3::Zero()});
  const membrane::hexagonal_membrane m({.radius = 5.5e-3,
                                        .z_bottom = 0.5e-3,
                                        .z_top = 7.5e-3,
                                        .particle_radius = 0.5e-3,
                                        .material = p.membrane});
  bond::bond_list bonds;
  membrane::build(sim, m, bonds);
  bond::attach(sim, bonds, bond::linear_bond{.normal_damping = 2e-3, .tangential_damping = 1e-3});
  const std::size_t bottom = sim.add_plane(
      {.name = "bottom", .point = vec3(0, 0, 0), .normal = vec3::UnitZ(), .material = p.loading_plate});
  const std::size_t top = sim.add_plane({.name = "top",
                                         .point = vec3(0, 0, 8e-3),
                                         .normal = -vec3::UnitZ(),
                                         .velocity = vec3(0, 0, -0.05),
                                         .material = p.loading_plate});
  CHECK_THROWS_WITH(membrane::tie_rings_to_platens(sim, bottom, 5), Contains("out of range"));
  membrane::tie_rings_to_platens(sim, bottom, top);
  std::vector<double> z0(sim.particles().size());
  for (std::size_t k = 0; k < z0.size(); ++k) z0[k] = sim.particles().position.z[k];
  sim.run(2000);  // 2 ms: the top platen comes down 0.1 mm
  const auto& s = sim.particles();
  for (std::size_t k = 0; k < s.size(); ++k) {
    const particle_id id = s.id[k];
    if (s.groups[k] & storage::group_top_ring) {
      CHECK(s.position.z[k] - z0[static_cast<std::size_t>(id)] == Approx(-0.1e-3).epsilon(1e-9));
      CHECK(s.position.z[k] == Approx(sim.plane(top).point.z() - 0.5e-3).epsilon(1e-9));
    } else if (s.groups[k] & storage::group_bottom_ring) {
      CHECK(s.position.z[k] == z0[static_cast<std::size_t>(id)]);
    }
  }
  // The free membrane between follows through its bonds: mid-height comes down about half as far.
  double sum = 0;
  std::size_t mid = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double start = z0[static_cast<std::size_t>(s.id[k])];
    if (start > 3.5e-3 && start < 4.5e-3) {
      sum += s.position.z[k] - start;
      ++mid;
    }
  }
  REQUIRE(mid > 0);
  CHECK(sum / static_cast<double>(mid) < -0.03e-3);
  CHECK(sum / static_cast<double>(mid) > -0.07e-3);
  // A ring particle the integrator would move is refused.
  sim.particles().groups[0] &= ~static_cast<std::uint32_t>(storage::group_fixed);
  CHECK_THROWS_WITH(membrane::tie_rings_to_platens(sim, bottom, top), Contains("group_fixed"));
  CHECK(membrane::set_top_ring_velocity(sim.particles(), vec3(0, 0, 1)) == m.layout().per_ring);
}

TEST_CASE("the membrane's triangles tile the cylinder, pointing outwards") {
  const membrane::hexagonal_membrane m({.radius = 0.0195, .z_bottom = 0.0005, .z_top = 0.0795});
  const auto& l = m.layout();
  const index_t first = 7;
  const auto tri = m.triangles(first);
  REQUIRE(tri.size() == 2 * l.per_ring * (l.rings - 1));
  const auto ps = m.particles();
  vec3 sum = vec3::Zero();
  real area = 0;
  std::vector<int> uses(ps.size(), 0);
  for (const auto& t : tri) {
    for (index_t v : t) {
      REQUIRE(v >= first);
      REQUIRE(v < first + ps.size());
      ++uses[v - first];
    }
    const vec3 &a = ps[t[0] - first].position, &b = ps[t[1] - first].position, &c = ps[t[2] - first].position;
    const vec3 an = 0.5 * (b - a).cross(c - a);
    const vec3 centroid = (a + b + c) / 3;
    CHECK(an.dot(vec3(centroid.x(), centroid.y(), 0)) > 0);  // outwards
    // Each triangle joins first neighbours only.
    CHECK((b - a).norm() < 1.5 * 2 * 0.0005);
    CHECK((c - a).norm() < 1.5 * 2 * 0.0005);
    sum += an;
    area += an.norm();
  }
  // A closed tube: the area vectors cancel. Each ring interval is an antiprism band of 2n
  // triangles of base c = 2 R sin(pi/n) and height sqrt(pitch^2 + (R (1 - cos(pi/n)))^2).
  CHECK(sum.norm() < 1e-12);
  const real n = static_cast<real>(l.per_ring), R = 0.0195;
  const real c = 2 * R * std::sin(std::numbers::pi / n);
  const real h = std::hypot(l.pitch, R * (1 - std::cos(std::numbers::pi / n)));
  CHECK(area == Approx(static_cast<real>(l.rings - 1) * n * c * h).epsilon(1e-9));
  // Inner particles belong to six triangles, the end rings to three.
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const bool end = k < l.per_ring || k >= ps.size() - l.per_ring;
    CHECK(uses[k] == (end ? 3 : 6));
  }
}
