// SPDX-License-Identifier: MIT
// With e = 1 and no friction, velocity Verlet keeps the total (kinetic + Hertz elastic) energy
// of a gas of 1,000 spheres in a closed box to 1e-6 relative over 1e5 steps.
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace granulartriax;

namespace {

template <class Sim>
double total_energy(const Sim& sim) {
  const auto& s = sim.particles();
  const auto& mt = sim.materials();
  double e = simulation::kinetic_energy(s);
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double overlap = s.radius[i] + s.radius[j] - (s.position(i) - s.position(j)).norm();
      if (overlap > 0)
        e += simulation::hertz_energy(mt.constants(s.material[i], s.material[j]).effective_youngs,
                                      s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]), overlap);
    }
    for (std::size_t w = 0; w < sim.planes(); ++w) {
      auto& plane = const_cast<Sim&>(sim).plane(w);
      const double overlap = s.radius[i] - plane.distance(s.position(i));
      if (overlap > 0)
        e += simulation::hertz_energy(mt.constants(s.material[i], plane.material).effective_youngs,
                                      s.radius[i], overlap);
    }
  }
  return e;
}

}  // namespace

TEST_CASE("energy: an elastic frictionless gas keeps its total energy to 1e-6 over 1e5 steps",
          "[numeric][energy]") {
  material::material_table table;
  const auto glass = table.add({"glass", 70e9, 0.22, 2500});
  table.set_pair(glass, glass, {1.0, 0.0, 0.0});
  const double radius = 0.001, box = 0.03;
  simulation::simulation<> sim(table, {.time_step = 2e-8, .gravity = vec3::Zero()});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_real_distribution<double> size(0.6, 1.0);
  for (int ix = 0; ix < 10; ++ix)
    for (int iy = 0; iy < 10; ++iy)
      for (int iz = 0; iz < 10; ++iz) {
        const vec3 x = vec3(ix + 0.5, iy + 0.5, iz + 0.5) * (box / 10);
        sim.add_particle({.position = x,
                          .radius = radius * size(rng),
                          .material = glass,
                          .velocity = vec3(u(rng), u(rng), u(rng)),
                          .angular_velocity = 100 * vec3(u(rng), u(rng), u(rng))});
      }
  const vec3 lo = vec3::Zero(), hi = vec3::Constant(box);
  for (int a = 0; a < 3; ++a) {
    sim.add_plane({.name = "lo", .point = lo, .normal = vec3::Unit(a), .material = glass});
    sim.add_plane({.name = "hi", .point = hi, .normal = -vec3::Unit(a), .material = glass});
  }
  sim.prepare();
  const double e0 = total_energy(sim);
  std::size_t contacts_seen = 0;
  sim.add_observer(
      1, [&](const auto& x) { contacts_seen += x.pair_stats().contacts + x.wall_stats().contacts; });
  sim.run(100000);
  const double e1 = total_energy(sim);
  INFO("E0 = " << e0 << " J, E1 = " << e1 << " J, contact-steps " << contacts_seen);
  CHECK(contacts_seen > 0);  // the gas did collide
  CHECK(std::abs(e1 - e0) / e0 < 1e-6);
}
