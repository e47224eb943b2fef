// SPDX-License-Identifier: MIT
// Tests of strain/aspect_ratio.hpp against hand-computed values.
#include <granulartriax/strain/aspect_ratio.hpp>

#include "strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace granulartriax;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("aspect ratio is 1 for the regular tetrahedron, whatever its pose", "[strain][aspect_ratio]") {
  // Alternate corners of a cube: a regular tetrahedron of edge sqrt(2).
  const vec3 a{0, 0, 0}, b{1, 1, 0}, c{1, 0, 1}, d{0, 1, 1};
  CHECK_THAT(strain::aspect_ratio(a, b, c, d), WithinAbs(1.0, 1e-12));
  CHECK_THAT(strain::aspect_ratio(b, a, c, d), WithinAbs(1.0, 1e-12));  // orientation flipped
  CHECK_THAT(strain::aspect_ratio(d, c, b, a), WithinAbs(1.0, 1e-12));
  const mat3 q = test::rotation(vec3{1, 2, 3}, 0.7);
  const vec3 t{5, -3, 2};
  const real s = 1e-3;
  CHECK_THAT(strain::aspect_ratio(s * q * a + t, s * q * b + t, s * q * c + t, s * q * d + t),
             WithinAbs(1.0, 1e-9));
  CHECK(strain::signed_volume(a, b, c, d) == Approx(-1.0 / 3.0));  // edge^3 / (6 sqrt 2), left-handed
  CHECK(strain::signed_volume(b, a, c, d) == Approx(1.0 / 3.0));
}

TEST_CASE("aspect ratio of the corner tetrahedron", "[strain][aspect_ratio]") {
  // (0,0,0),(1,0,0),(0,1,0),(0,0,1): R = sqrt(3)/2, r = 1/(3 + sqrt 3), R/(3r) = (sqrt 3 + 1)/2.
  const real expected = (std::sqrt(3.0) + 1) / 2;
  CHECK_THAT(strain::aspect_ratio(vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0, 1, 0}, vec3{0, 0, 1}),
             WithinRel(expected, 1e-14));
  CHECK_THAT(strain::aspect_ratio(vec3{0, 0, 1}, vec3{0, 1, 0}, vec3{1, 0, 0}, vec3{0, 0, 0}),
             WithinRel(expected, 1e-14));
}

TEST_CASE("aspect ratio grows without bound for degenerate tetrahedra", "[strain][aspect_ratio]") {
  for (const real eps : {1e-1, 1e-2, 1e-4, 1e-8}) {
    // Sliver: the corners of a unit square lifted alternately by +-eps. Every edge is 1 or
    // sqrt 2 long, yet the volume is 2 eps / 3: R stays near sqrt(2)/2 while r = 3V/S ~ eps,
    // so R/(3r) ~ 0.24/eps.
    const real sliver =
        strain::aspect_ratio(vec3{0, 0, eps}, vec3{1, 0, -eps}, vec3{1, 1, eps}, vec3{0, 1, -eps});
    CAPTURE(eps, sliver);
    CHECK(sliver > 0.1 / eps);
    // Needle: a unit triangle and a far apex.
    const real needle = strain::aspect_ratio(vec3{0, 0, 0}, vec3{eps, 0, 0}, vec3{0, eps, 0}, vec3{0, 0, 1});
    CHECK(needle > 0.1 / eps);
    // Cap: an apex just above the centroid of a triangle.
    const real cap =
        strain::aspect_ratio(vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0.5, 0.8, 0}, vec3{0.5, 0.3, eps});
    CHECK(cap > 0.1 / eps);
  }
  const real inf = std::numeric_limits<real>::infinity();
  CHECK(strain::aspect_ratio(vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0, 1, 0}, vec3{1, 1, 0}) == inf);
  CHECK(strain::aspect_ratio(vec3{0, 0, 0}, vec3{0, 0, 0}, vec3{0, 1, 0}, vec3{0, 0, 1}) == inf);
}
