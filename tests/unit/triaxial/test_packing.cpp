// SPDX-License-Identifier: MIT
// The specimen's packing fractions by hand: the overall fraction of spheres counted by hand, the
// bulk's of whole spheres with the margin left out.
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>
#include <granulartriax/triaxial/packing.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;

TEST_CASE("bulk_packing_fraction leaves the margin out, packing_fraction_in by hand") {
  material::material_table t;
  t.add({"glass", 70e9, 0.22, 2500});
  // Spheres of 0.9 mm on a cubic lattice of 2 mm filling +-12 mm, kept where they lie wholly
  // inside or wholly outside the bulk of a "mould" of radius 14 mm between z = -12 and 12 mm,
  // 4 mm in (radius 10 mm, z from -8 to 8 mm): then the bulk fraction is exactly the volume of
  // those inside over the bulk's.
  const real r = 0.9e-3, R = 10e-3, z0 = -8e-3, z1 = 8e-3;
  storage::particle_store s;
  real inside = 0;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k) {
        const vec3 x = 2e-3 * vec3(i, j, k);
        const real rho = std::hypot(x.x(), x.y());
        const bool in = rho + r <= R && x.z() - r >= z0 && x.z() + r <= z1;
        const bool out = rho - r >= R || x.z() + r <= z0 || x.z() - r >= z1;
        if (!in && !out) continue;
        s.add({.position = x, .radius = r}, t);
        if (in) inside += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      }
  const real exact = inside / (std::numbers::pi * R * R * (z1 - z0));
  CHECK(triaxial::bulk_packing_fraction(s, 0, 0, 14e-3, -12e-3, 12e-3, 4e-3) == Approx(exact).epsilon(3e-3));
  CHECK(triaxial::bulk_packing_fraction(s, 0, 0, 14e-3, -12e-3, 12e-3, 14e-3) == 0);  // no bulk left
  // 10 spheres of 1 mm in R = 5 mm, h = 10 mm: 10 (4/3) pi 1e-9 / (pi 25e-6 1e-2) = 0.05333...
  storage::particle_store ten;
  for (int k = 0; k < 10; ++k) ten.add({.position = vec3(0, 0, 3e-3 * k), .radius = 1e-3}, t);
  CHECK(triaxial::packing_fraction_in(ten, 5e-3, 10e-3) == Approx(40.0 / 750));
}
