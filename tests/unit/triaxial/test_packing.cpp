// SPDX-License-Identifier: MIT
// The specimen's packing fractions by hand: the overall fraction of spheres counted by hand, the
// bulk's of whole spheres with the margin left out.
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>
#include <granulartriax/triaxial/packing.hpp>

#include "whole_spheres.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace granulartriax;

TEST_CASE("bulk_packing_fraction leaves the margin out, packing_fraction_in by hand") {
  material::material_table t;
  t.add({"glass", 70e9, 0.22, 2500});
  // The bulk of a "mould" of radius 14 mm between z = -12 and 12 mm, 4 mm in: radius 10 mm, z from
  // -8 to 8 mm, whose solid fraction test::whole_spheres knows exactly.
  const auto [s, exact] = test::whole_spheres({.radius = 10e-3, .z_min = -8e-3, .z_max = 8e-3});
  CHECK(triaxial::bulk_packing_fraction(s, 0, 0, 14e-3, -12e-3, 12e-3, 4e-3) == Approx(exact).epsilon(3e-3));
  CHECK(triaxial::bulk_packing_fraction(s, 0, 0, 14e-3, -12e-3, 12e-3, 14e-3) == 0);  // no bulk left
  // 10 spheres of 1 mm in R = 5 mm, h = 10 mm: 10 (4/3) pi 1e-9 / (pi 25e-6 1e-2) = 0.05333...
  storage::particle_store ten;
  for (int k = 0; k < 10; ++k) ten.add({.position = vec3(0, 0, 3e-3 * k), .radius = 1e-3}, t);
  CHECK(triaxial::packing_fraction_in(ten, 5e-3, 10e-3) == Approx(40.0 / 750));
}
