// SPDX-License-Identifier: MIT
// Tests of strain/slice.hpp: barycentric interpolation on a y-normal plane is exact for a linear field.
#include <granulartriax/strain/slice.hpp>

#include "../strain/strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace granulartriax;

TEST_CASE("slice of one tetrahedron: barycentric values and the outside", "[strain][slice]") {
  const std::vector<particle_id> ids{1, 2, 3, 4};
  const std::vector<vec3> x{{0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  const strain::delaunay_mesh mesh(ids, x);
  REQUIRE(mesh.num_elements() == 1);
  // The plane y = 0.5 through the centroid (0.5, 0.5, 0.5); node values 1, 2, 3, 4: the value
  // at the centroid is their mean, 2.5.
  const std::vector<real> v{1, 2, 3, 4};
  const strain::slice_grid g{0.5, 0, 1, 0, 1, 3, 3};
  const auto s = strain::sample_slice(mesh, v, g);
  REQUIRE(s.value.size() == 9);
  CHECK(s.inside(4));
  CHECK(s.value[4] == Approx(2.5));
  CHECK(s.element[4] == 0);
  // Corners of the square are outside the tetrahedron (y = 0.5 cuts it in a square of
  // vertices (0.5, 0, 0.5)... (x, z) in {(0.5, 0), (1, 0.5), (0.5, 1), (0, 0.5)}).
  CHECK_FALSE(s.inside(0));
  CHECK(std::isnan(s.value[0]));
  CHECK(s.element[0] == s.no_element);
  // (0.5, 0.5, 0) is the midpoint of edge 0-1 (on the boundary): value (1 + 2) / 2.
  CHECK(s.inside(1));
  CHECK(s.value[1] == Approx(1.5));
  CHECK(s.num_inside() == 5);
}

TEST_CASE("slice through a random packing reproduces a linear field exactly", "[strain][slice]") {
  const auto p = test::random_packing(800, 0.0015, 0.3, 42);
  const vec3 grad{0.7, -1.3, 2.1};
  std::vector<real> v;
  for (const auto& c : p.centre) v.push_back(0.25 + grad.dot(c));

  SECTION("the paper's filter") {
    const strain::delaunay_mesh mesh(p.id, p.centre);
    const auto g = strain::slice_through_axis(mesh, 41, 41);
    CHECK(g.y == Approx(p.side / 2).epsilon(0.05));
    const auto s = strain::sample_slice(mesh, v, g);
    REQUIRE(s.num_inside() > 41 * 41 / 2);
    for (std::size_t k = 0; k < g.nz; ++k)
      for (std::size_t i = 0; i < g.nx; ++i) {
        const std::size_t q = k * g.nx + i;
        if (!s.inside(q)) continue;
        const real expected = 0.25 + grad.dot(vec3{g.x(i), g.y, g.z(k)});
        CHECK(s.value[q] == Approx(expected).epsilon(1e-12).margin(1e-14));
      }
  }
  SECTION("no filter: every grid point well inside the hull is found") {
    const strain::delaunay_mesh mesh(p.id, p.centre,
                                     {.max_aspect_ratio = std::numeric_limits<real>::infinity()});
    const real lo = 0.15 * p.side, hi = 0.85 * p.side;
    const strain::slice_grid g{0.5 * p.side, lo, hi, lo, hi, 30, 30};
    const auto s = strain::sample_slice(mesh, v, g);
    CHECK(s.num_inside() == g.size());
    real worst = 0;
    for (std::size_t k = 0; k < g.nz; ++k)
      for (std::size_t i = 0; i < g.nx; ++i)
        worst =
            std::max(worst, std::abs(s.value[k * g.nx + i] - (0.25 + grad.dot(vec3{g.x(i), g.y, g.z(k)}))));
    CHECK(worst < 1e-13);
  }
}

TEST_CASE("sample_slice rejects bad input", "[strain][slice]") {
  const std::vector<particle_id> ids{1, 2, 3, 4};
  const std::vector<vec3> x{{0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  const strain::delaunay_mesh mesh(ids, x);
  const std::vector<real> v{1, 2, 3, 4};
  CHECK_THROWS_WITH(strain::sample_slice(mesh, std::vector<real>{1, 2}, {0.5, 0, 1, 0, 1, 3, 3}),
                    Catch::Contains("2 values for a mesh of 4 nodes"));
  CHECK_THROWS_AS(strain::sample_slice(mesh, v, {0.5, 0, 1, 0, 1, 1, 3}), config_error);
  CHECK_THROWS_AS(strain::sample_slice(mesh, v, {0.5, 1, 0, 0, 1, 3, 3}), config_error);
}
