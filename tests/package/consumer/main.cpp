// SPDX-License-Identifier: MIT
// Consumer: drops a glass bead on a plate and checks that it comes to rest on it.
#include <granulartriax/granulartriax.hpp>
#ifdef CONSUMER_WITH_STRAIN
#include <granulartriax/strain/strain.hpp>
#endif

#include <cmath>
#include <cstdio>

int main() {
  using namespace granulartriax;
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = 3e-7});
  sim.add_particle({.position = vec3(0, 0, 0.0025), .radius = 0.0015, .material = paper.glass});
  sim.add_plane({.name = "plate", .material = paper.glass});
  sim.run(600000); // 0.18 s: falls 1 mm, bounces with e = 0.7 (about 0.1 s), comes to rest
  const double z = sim.particles().position.z[0];
  std::printf("granulartriax %s: bead at z = %.6f m (radius 0.0015 m)\n", version_string, z);
#ifdef CONSUMER_WITH_STRAIN
  std::printf("strain component available\n");
#endif
  return std::abs(z - 0.0015) < 1e-5 ? 0 : 1;
}
