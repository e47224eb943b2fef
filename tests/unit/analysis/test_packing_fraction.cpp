// SPDX-License-Identifier: MIT
// analysis::packing_fraction against geometry: whole spheres of two sizes, the union of two
// overlapping ones (the lens formula), one sphere in a cylinder, bad regions rejected.
#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include "whole_spheres.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <utility>

using namespace granulartriax;

namespace {

material::material_table one_material() {
  material::material_table t;
  t.add({"glass", 70e9, 0.22, 2500});
  return t;
}

}  // namespace

TEST_CASE("packing_fraction of whole spheres of two sizes is their volume over the region's") {
  const analysis::cylinder_region c{
      .centre_x = 0.3e-3, .centre_y = -0.2e-3, .radius = 9e-3, .z_min = -7e-3, .z_max = 8e-3};
  const auto [s, exact] = test::whole_spheres(c);
  REQUIRE(exact > 0.2);  // hundreds of spheres inside
  CHECK(analysis::packing_fraction(s, c, 0.6e-3 / 10) == Approx(exact).epsilon(3e-3));
}

TEST_CASE("packing_fraction counts the union of overlapping spheres once") {
  // Two spheres of r = 1 mm, centres 1 mm apart on the axis: the union is 2 (4/3) pi r^3 less the
  // lens pi (4r + d)(2r - d)^2 / 12 = 5 pi / 12 mm^3, i.e. 9 pi / 4 mm^3; over the cylinder of
  // radius 3 mm from z = -2 to 3 mm (45 pi mm^3), exactly 0.05.
  const auto t = one_material();
  storage::particle_store s;
  s.add({.position = vec3(0, 0, 0), .radius = 1e-3}, t);
  s.add({.position = vec3(0, 0, 1e-3), .radius = 1e-3}, t);
  CHECK(analysis::packing_fraction(s, {0, 0, 3e-3, -2e-3, 3e-3}, 1e-3 / 20) == Approx(0.05).epsilon(1e-2));
}

TEST_CASE("packing_fraction of one sphere inside a cylinder is its volume over the cylinder's") {
  const auto t = one_material();
  storage::particle_store s;
  const real r = 1e-3;
  s.add({.position = vec3(0.5e-3, 0, 1e-3), .radius = r}, t);
  // Cylinder of radius 2r and height 4r around it: (4/3 pi r^3) / (pi (2r)^2 4r) = 1/12.
  const real phi = analysis::packing_fraction(s, {0, 0, 2 * r, -1e-3, 3e-3}, r / 20);
  CHECK(phi == Approx(1.0 / 12).epsilon(1e-2));
  // A sphere wholly outside the region counts nothing.
  CHECK(analysis::packing_fraction(s, {0, 0, 2 * r, 5e-3, 6e-3}, r / 20) == 0);
}

TEST_CASE("packing_fraction rejects an empty region and a bad resolution") {
  const auto t = one_material();
  storage::particle_store s;
  s.add({.position = vec3(0, 0, 0), .radius = 1e-3}, t);
  CHECK_THROWS_AS(analysis::packing_fraction(s, {0, 0, 0, 0, 1e-3}, 1e-4), config_error);
  CHECK_THROWS_AS(analysis::packing_fraction(s, {0, 0, 1e-3, 1e-3, 1e-3}, 1e-4), config_error);
  CHECK_THROWS_AS(analysis::packing_fraction(s, {0, 0, 1e-3, 0, 1e-3}, 0), config_error);
}
