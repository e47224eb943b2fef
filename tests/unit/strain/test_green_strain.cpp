// SPDX-License-Identifier: MIT
// Tests of strain/green_strain.hpp against hand-computed strains.
#include <granulartriax/strain/green_strain.hpp>

#include "strain_test_support.hpp"

#include <catch2/catch.hpp>

using namespace granulartriax;

TEST_CASE("Green strain of stretch, shear and rotation", "[strain][green_strain]") {
  mat3 f = mat3::Identity();
  f(0, 0) = 1.1;  // stretch 10 % along x: E_xx = (1.21 - 1) / 2 = 0.105
  mat3 e = strain::green_strain(f);
  CHECK(e(0, 0) == Approx(0.105).epsilon(1e-15));
  CHECK(e.norm() == Approx(0.105).epsilon(1e-15));

  f = mat3::Identity();
  f(0, 1) = 0.2;  // simple shear x += 0.2 y: E_xy = E_yx = 0.1, E_yy = 0.02
  e = strain::green_strain(f);
  CHECK(e(0, 1) == Approx(0.1));
  CHECK(e(1, 0) == Approx(0.1));
  CHECK(e(1, 1) == Approx(0.02));
  CHECK(e(0, 0) == 0);
  CHECK(e(2, 2) == 0);

  // A finite rotation: zero Green strain (the small-strain tensor would give 1 - cos 60° = 0.5).
  e = strain::green_strain(test::rotation(vec3{0, 0, 1}, 3.141592653589793 / 3));
  CHECK(e.cwiseAbs().maxCoeff() < 1e-15);
}
