// SPDX-License-Identifier: MIT
// The follower pressure: zero net force on any closed surface, vertex forces that follow the
// local area, and the pressure on a cylinder.
#include <granulartriax/confinement/confinement.hpp>
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace granulartriax;

namespace {

/// A closed triangulated cylinder (capped by two fans), outward-oriented, vertices jittered.
struct closed_surface {
  storage::particle_store store;
  std::vector<std::array<index_t, 3>> triangles;
};

closed_surface capped_cylinder(int rings, int per_ring, double jitter, std::uint64_t seed) {
  closed_surface c;
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  auto add = [&](vec3 x) {
    storage::particle_init p;
    p.radius = 1e-4;
    p.position = x + vec3(u(rng), u(rng), u(rng));
    return c.store.add(p, t);
  };
  const index_t bottom = add(vec3(0, 0, 0)), top = add(vec3(0, 0, 1));
  std::vector<std::vector<index_t>> ring(rings);
  for (int k = 0; k < rings; ++k)
    for (int j = 0; j < per_ring; ++j) {
      const double a = 2 * std::numbers::pi * j / per_ring;
      ring[k].push_back(add(vec3(std::cos(a), std::sin(a), static_cast<double>(k) / (rings - 1))));
    }
  for (int j = 0; j < per_ring; ++j) {
    const int n = (j + 1) % per_ring;
    for (int k = 0; k + 1 < rings; ++k) {
      // Counter-clockwise seen from outside: (b - a) x (c - a) points away from the axis.
      c.triangles.push_back({ring[k][j], ring[k][n], ring[k + 1][n]});
      c.triangles.push_back({ring[k][j], ring[k + 1][n], ring[k + 1][j]});
    }
    c.triangles.push_back({bottom, ring[0][n], ring[0][j]});
    c.triangles.push_back({top, ring[rings - 1][j], ring[rings - 1][n]});
  }
  return c;
}

}  // namespace

TEST_CASE("follower_pressure: a closed deformed surface gets zero net force", "[confinement][follower]") {
  for (double jitter : {0.0, 0.05, 0.2}) {
    DYNAMIC_SECTION("jitter " << jitter) {
      auto c = capped_cylinder(8, 24, jitter, 4);
      confinement::follower_pressure::apply(c.store, 1e5, c.triangles);
      vec3 net = vec3::Zero();
      double scale = 0;
      for (std::size_t i = 0; i < c.store.size(); ++i) {
        net += c.store.force(i);
        scale += c.store.force(i).norm();
      }
      CHECK(net.norm() < 1e-12 * scale);
    }
  }
}

TEST_CASE("follower_pressure: the lateral force equals P times the projected area and follows stretching",
          "[confinement][follower]") {
  auto c = capped_cylinder(11, 200, 0.0, 1);
  const double p = 5e4;
  confinement::follower_pressure::apply(c.store, p, c.triangles);
  // The lateral surface pushes inwards with P per unit area: for the inscribed polygon prism
  // (perimeter 2 n sin(pi/n), height 1) each facet's force P A lies at pi/n from the radial
  // direction of its vertices, so the radial components sum to P * perimeter * cos(pi/n).
  double radial = 0;
  for (std::size_t i = 2; i < c.store.size(); ++i) {
    const vec3 x = c.store.position(i);
    radial -= c.store.force(i).dot(vec3(x.x(), x.y(), 0).normalized());
  }
  const double perimeter = 2 * 200 * std::sin(std::numbers::pi / 200);
  CHECK(radial == Approx(p * perimeter * std::cos(std::numbers::pi / 200)).epsilon(1e-9));
  // Stretch the surface by 30 % axially: each lateral vertex force grows by 30 %.
  const vec3 before = c.store.force(2 + 5 * 200 + 7);
  c.store.force.fill_zero();
  for (std::size_t i = 0; i < c.store.size(); ++i) c.store.position.z[i] *= 1.3;
  confinement::follower_pressure::apply(c.store, p, c.triangles);
  const vec3 after = c.store.force(2 + 5 * 200 + 7);
  CHECK(after.norm() == Approx(1.3 * before.norm()).epsilon(1e-9));
}

TEST_CASE("follower_pressure: triangles follow a re-sort of the store", "[confinement][follower]") {
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table,
                               {.time_step = 2e-7, .gravity = vec3::Zero(), .resort_interval = 1});
  auto c = capped_cylinder(4, 12, 0.0, 1);
  for (std::size_t i = 0; i < c.store.size(); ++i)
    sim.add_particle({.position = c.store.position(i) * 0.01,
                      .radius = 1e-4,
                      .material = paper.membrane,
                      .velocity = vec3(0, 0, 500.0 * static_cast<double>(i % 3))});
  confinement::follower_pressure conf({.pressure = 1e4, .ramp = {-2, 1}}, c.triangles);
  conf.install(sim);
  sim.prepare();
  std::vector<vec3> by_id(sim.particles().size());
  for (std::size_t i = 0; i < by_id.size(); ++i)
    by_id[static_cast<std::size_t>(sim.particles().id[i])] = sim.particles().force(i);
  // Drive re-sorts: particles move, the list is rebuilt and the store re-sorted.
  const std::size_t before = sim.neighbours().rebuilds();
  sim.run(200);
  REQUIRE(sim.neighbours().rebuilds() > before);
  // Recompute by hand by id: the hook's triangles must still name the same particles.
  auto& s = sim.particles();
  std::vector<index_t> slot(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    slot[static_cast<std::size_t>(s.id[i])] = static_cast<index_t>(i);
  std::vector<vec3> expected(s.size(), vec3::Zero());
  for (const auto& t : c.triangles) {
    const vec3 f = confinement::triangle_vertex_force(s.position(slot[t[0]]), s.position(slot[t[1]]),
                                                      s.position(slot[t[2]]), 1e4);
    for (index_t v : t) expected[v] += f;
  }
  double worst = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    worst = std::max(worst, (s.force(i) - expected[static_cast<std::size_t>(s.id[i])]).norm());
  double largest = 0;
  for (const auto& f : expected) largest = std::max(largest, f.norm());
  INFO("worst difference " << worst << " N of a largest force of " << largest << " N");
  // A wrong triangle after the re-sort is off by the order of the largest force; rounding (of
  // the store's sums, and fused multiply-adds in a native build) by 1e-16 of it.
  CHECK(worst <= 1e-14 * largest);
}
