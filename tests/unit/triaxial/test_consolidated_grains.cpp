// SPDX-License-Identifier: MIT
// A consolidated specimen is accepted with its grains pressed into the mould and the floor, and
// refused when it belongs to another mould.
#include <granulartriax/triaxial/consolidation.hpp>

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace granulartriax;

namespace {

io::snapshot one_grain(vec3 position, real radius) {
  io::snapshot s;
  s.id = {7};
  s.position = {position};
  s.radius = {radius};
  s.species = {0};
  return s;
}

}  // namespace

TEST_CASE("consolidated grains: the overlaps of a pour at rest are accepted, another mould is refused") {
  triaxial::specimen_params sp;  // mould radius 19 mm, floor at 0
  const real r = 2.5e-3, R = sp.mould_radius;
  // A paper-size pour of 5 mm beads left grains 1.31e-3 r into the floor and 1.45e-3 r into the
  // mould (studies/convergence.sh, seed 1), under the weight of 80 mm of glass.
  const real pressed = 1.5e-3 * r;
  CHECK(triaxial::consolidated_grains(one_grain({0, 0, r - pressed}, r), sp, 0, "f.csv").size() == 1);
  CHECK(triaxial::consolidated_grains(one_grain({R - r + pressed, 0, 0.01}, r), sp, 0, "f.csv").size() == 1);
  // Beyond a tenth of the radius: not a grain resting on the wall.
  CHECK_THROWS_WITH(triaxial::consolidated_grains(one_grain({0, 0, r - 0.2 * r}, r), sp, 0, "f.csv"),
                    Catch::Contains("f.csv: particle 7 lies outside the mould"));
  CHECK_THROWS_AS(triaxial::consolidated_grains(one_grain({0, R - r + 0.2 * r, 0.01}, r), sp, 0, "f.csv"),
                  config_error);
  // A specimen of a 38 mm mould read into a 30 mm one.
  sp.mould_radius = 0.015;
  CHECK_THROWS_AS(triaxial::consolidated_grains(one_grain({R - r, 0, 0.01}, r), sp, 0, "f.csv"),
                  config_error);
}
