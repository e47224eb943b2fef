// SPDX-License-Identifier: MIT
// Tests of strain/delaunay_mesh.hpp: the aspect-ratio filter, matching by id, input errors.
#include <granulartriax/strain/delaunay_mesh.hpp>

#include "strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace granulartriax;

namespace {

/// Requires `f` to throw config_error whose message contains every one of `needles`.
template <class F>
void require_config_error(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    FAIL("expected config_error");
  } catch (const config_error& e) {
    const std::string what = e.what();
    INFO(what);
    for (const auto& n : needles) CHECK(what.find(n) != std::string::npos);
  }
}

std::vector<particle_id> ids_of(std::size_t n) {
  std::vector<particle_id> ids;
  for (std::size_t i = 0; i < n; ++i) ids.push_back(static_cast<particle_id>(10 * i + 3));
  return ids;
}

}  // namespace

TEST_CASE("mesh of one regular tetrahedron keeps it", "[strain][delaunay_mesh]") {
  const std::vector<vec3> x{{0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  const strain::delaunay_mesh mesh(ids_of(4), x);
  REQUIRE(mesh.num_cells() == 1);
  REQUIRE(mesh.num_elements() == 1);
  CHECK(mesh.num_dropped() == 0);
  CHECK(mesh.aspect_ratio(0) == Approx(1.0));
  CHECK(mesh.volume(0) == Approx(1.0 / 3.0));
  auto nodes = mesh.nodes(0);
  std::sort(nodes.begin(), nodes.end());
  CHECK(nodes == std::array<index_t, 4>{0, 1, 2, 3});
  // Positively oriented, and F of the reference itself is the identity.
  const auto& n = mesh.nodes(0);
  CHECK(strain::signed_volume(x[n[0]], x[n[1]], x[n[2]], x[n[3]]) > 0);
  CHECK((mesh.deformation_gradient(0, x) - mat3::Identity()).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("the aspect-ratio filter drops a sliver and keeps the regular elements",
          "[strain][delaunay_mesh]") {
  // A sliver (unit square, corners lifted by +-0.01: aspect ratio ~ 24) under an apex. The apex is
  // outside the sliver's circumsphere (centre ~ (0.5, 0.5, 0), radius ~ 0.71), so the Delaunay
  // mesh is the sliver plus the two tetrahedra joining the apex to its upper faces.
  const real eps = 0.01;
  const std::vector<vec3> x{{0, 0, eps}, {1, 0, -eps}, {1, 1, eps}, {0, 1, -eps}, {0.5, 0.5, 1.0}};
  const strain::delaunay_mesh mesh(ids_of(5), x);
  REQUIRE(mesh.num_cells() == 3);
  REQUIRE(mesh.num_dropped() == 1);
  REQUIRE(mesh.num_elements() == 2);
  REQUIRE(mesh.dropped_aspect_ratios().size() == 1);
  CHECK(mesh.dropped_aspect_ratios()[0] > 20);
  CHECK(mesh.dropped_aspect_ratios()[0] == Approx(strain::aspect_ratio(x[0], x[1], x[2], x[3])));
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const auto& n = mesh.nodes(e);
    CHECK(std::find(n.begin(), n.end(), index_t{4}) != n.end());  // every kept element has the apex
    CHECK(mesh.aspect_ratio(e) <= 5);
  }
  // With no limit the sliver is kept.
  const strain::delaunay_mesh all(ids_of(5), x, {.max_aspect_ratio = std::numeric_limits<real>::infinity()});
  CHECK(all.num_elements() == 3);
  CHECK(all.num_dropped() == 0);
}

TEST_CASE("the filter on a random packing: kept <= limit < dropped", "[strain][delaunay_mesh]") {
  const auto p = test::random_packing(1500, 1.5e-3, 0.3, 7);
  for (const real limit : {1.5, 2.0, 5.0, 20.0}) {
    CAPTURE(limit);
    const strain::delaunay_mesh mesh(p.id, p.centre, {.max_aspect_ratio = limit});
    CHECK(mesh.num_elements() + mesh.num_dropped() == mesh.num_cells());
    CHECK(mesh.num_cells() > 5 * p.id.size());  // ~6.5 tetrahedra per point in 3D
    for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
      const auto& n = mesh.nodes(e);
      const real ratio = strain::aspect_ratio(p.centre[n[0]], p.centre[n[1]], p.centre[n[2]], p.centre[n[3]]);
      REQUIRE(ratio <= limit);
      REQUIRE(mesh.aspect_ratio(e) == ratio);
      REQUIRE(mesh.volume(e) > 0);
    }
    for (const real r : mesh.dropped_aspect_ratios()) REQUIRE(r > limit);
  }
  const strain::delaunay_mesh strict(p.id, p.centre, {.max_aspect_ratio = 1.5});
  const strain::delaunay_mesh loose(p.id, p.centre, {.max_aspect_ratio = 20});
  CHECK(strict.num_elements() < loose.num_elements());
}

TEST_CASE("matching by id rearranges rows into node order", "[strain][delaunay_mesh]") {
  const auto p = test::random_packing(300, 1.0, 0.3, 3);
  const strain::delaunay_mesh mesh(p.id, p.centre);
  std::vector<std::size_t> perm(p.id.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(11));
  std::vector<particle_id> ids;
  std::vector<vec3> x;
  for (const auto k : perm) {
    ids.push_back(p.id[k]);
    x.push_back(2.0 * p.centre[k]);
  }
  const auto matched = mesh.match(ids, x);
  REQUIRE(matched.size() == p.id.size());
  for (std::size_t k = 0; k < matched.size(); ++k) CHECK(matched[k] == 2.0 * p.centre[k]);
  CHECK(mesh.index_of(p.id[17]) == 17);
  CHECK(mesh.index_of(-5) == mesh.num_nodes());

  // Errors name the problem and the ids.
  auto missing_ids = ids;
  auto missing_x = x;
  const particle_id gone = missing_ids.back();
  missing_ids.pop_back();
  missing_x.pop_back();
  require_config_error([&] { (void)mesh.match(missing_ids, missing_x); },
                       {"1 id (" + std::to_string(gone) + ")", "missing from the current configuration"});
  auto extra_ids = ids;
  auto extra_x = x;
  extra_ids.push_back(-42);
  extra_x.push_back(vec3::Zero());
  require_config_error([&] { (void)mesh.match(extra_ids, extra_x); }, {"(-42)", "not in the reference"});
  auto dup_ids = ids;
  dup_ids[5] = dup_ids[9];
  require_config_error([&] { (void)mesh.match(dup_ids, x); },
                       {"duplicate id " + std::to_string(ids[9]), "rows 5 and 9"});
  auto nan_x = x;
  nan_x[3].y() = std::numeric_limits<real>::quiet_NaN();
  require_config_error([&] { (void)mesh.match(ids, nan_x); }, {"non-finite position"});
  require_config_error([&] { (void)mesh.match(ids, missing_x); }, {"ids but", "positions"});
}

TEST_CASE("mesh input errors", "[strain][delaunay_mesh]") {
  const std::vector<vec3> tet{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  require_config_error(
      [&] { strain::delaunay_mesh(ids_of(3), std::vector<vec3>(tet.begin(), tet.begin() + 3)); },
      {"at least 4 particles, got 3"});
  require_config_error([&] { strain::delaunay_mesh(ids_of(3), tet); }, {"3 ids but 4 reference positions"});
  std::vector<particle_id> dup{1, 2, 3, 2};
  require_config_error([&] { strain::delaunay_mesh(dup, tet); }, {"duplicate id 2", "rows 1 and 3"});
  const std::vector<vec3> plane{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.3, 0.7, 0}, {2, 5, 0}};
  require_config_error([&] { strain::delaunay_mesh(ids_of(6), plane); },
                       {"all 6 reference points are coplanar"});
  const std::vector<vec3> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  require_config_error([&] { strain::delaunay_mesh(ids_of(4), line); }, {"collinear"});
  auto twice = tet;
  twice.push_back(tet[2]);
  require_config_error([&] { strain::delaunay_mesh(ids_of(5), twice); },
                       {"have the same reference position", "23", "43"});
  auto nan = tet;
  nan[1].x() = std::numeric_limits<real>::infinity();
  require_config_error([&] { strain::delaunay_mesh(ids_of(4), nan); }, {"particle 13 (row 1)", "non-finite"});
  require_config_error([&] { strain::delaunay_mesh(ids_of(4), tet, {.max_aspect_ratio = 0.5}); },
                       {"max_aspect_ratio must be >= 1"});
  require_config_error(
      [&] {
        strain::delaunay_mesh(ids_of(4), tet, {.max_aspect_ratio = std::numeric_limits<real>::quiet_NaN()});
      },
      {"max_aspect_ratio"});
}
