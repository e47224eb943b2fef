// SPDX-License-Identifier: MIT
// Consumer: drops a glass bead on a plate and checks that it comes to rest on it.
#include <granulartriax/granulartriax.hpp>
#ifdef CONSUMER_WITH_STRAIN
#include <granulartriax/strain/strain.hpp>
#endif

#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

int main() {
  using namespace granulartriax;
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = 3e-7});
  sim.add_particle({.position = vec3(0, 0, 0.0025), .radius = 0.0015, .material = paper.glass});
  sim.add_plane({.name = "plate", .material = paper.glass});
  sim.run(600000);  // 0.18 s: falls 1 mm, bounces with e = 0.7 (about 0.1 s), comes to rest
  const double z = sim.particles().position.z[0];
  std::printf("granulartriax %s: bead at z = %.6f m (radius 0.0015 m)\n", version_string, z);
  bool ok = std::abs(z - 0.0015) < 1e-5;
#ifdef CONSUMER_WITH_STRAIN
  // A 2% stretch along z of a 4 x 4 x 4 jittered lattice: every particle's E_zz = 0.0202.
  std::vector<particle_id> ids;
  std::vector<vec3> ref, cur;
  for (int i = 0; i < 64; ++i) {
    const vec3 x(i % 4 + 0.1 * std::sin(i), (i / 4) % 4 + 0.1 * std::cos(3.0 * i),
                 i / 16 + 0.1 * std::sin(7.0 * i));
    ids.push_back(i);
    ref.push_back(x);
    cur.push_back(vec3(x.x(), x.y(), 1.02 * x.z()));
  }
  const auto e = strain::compute_strain(std::span<const particle_id>(ids), std::span<const vec3>(ref),
                                        std::span<const particle_id>(ids), std::span<const vec3>(cur));
  std::printf("strain component: E_zz of particle 0 = %.6f (expected 0.020200)\n", e.green[0](2, 2));
  ok = ok && e.has_strain(0) && std::abs(e.green[0](2, 2) - 0.0202) < 1e-9;
#endif
  return ok ? 0 : 1;
}
