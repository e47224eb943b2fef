// SPDX-License-Identifier: MIT
// Tests of strain/element_average.hpp, gradient_average.hpp, concepts.hpp and compute_strain.hpp
// against a brute-force oracle (per particle, a search over all elements) and by-id matching.
#include <granulartriax/strain/strain.hpp>

#include "strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace granulartriax;

static_assert(strain::StrainEstimator<strain::element_average>);
static_assert(strain::StrainEstimator<strain::gradient_average>);
static_assert(!strain::StrainEstimator<int>);
static_assert(!strain::StrainEstimator<strain::particle_strain>);

namespace {

struct no_name {  // estimate() but no name: not a model
  strain::particle_strain estimate(const strain::delaunay_mesh&, std::span<const vec3>) const { return {}; }
};
static_assert(!strain::StrainEstimator<no_name>);

/// Random non-affine configuration: x = F X + noise.
std::vector<vec3> jiggle(const std::vector<vec3>& x, const mat3& f, real sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<real> g(0, sigma);
  std::vector<vec3> out;
  for (const auto& p : x) out.push_back(f * p + vec3{g(rng), g(rng), g(rng)});
  return out;
}

/// The estimator's definition evaluated the slow way: for each particle, scan every element.
strain::particle_strain oracle(const strain::delaunay_mesh& mesh, const std::vector<vec3>& ref,
                               const std::vector<vec3>& cur, bool average_gradients,
                               strain::element_weight weight) {
  strain::particle_strain out;
  for (std::size_t p = 0; p < mesh.num_nodes(); ++p) {
    mat3 sum = mat3::Zero();
    real wsum = 0;
    std::uint32_t count = 0;
    for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
      const auto& n = mesh.nodes(e);
      if (std::find(n.begin(), n.end(), p) == n.end()) continue;
      mat3 dm, ds;
      for (int k = 0; k < 3; ++k) {
        dm.col(k) = ref[n[k + 1]] - ref[n[0]];
        ds.col(k) = cur[n[k + 1]] - cur[n[0]];
      }
      const mat3 f = ds * dm.inverse();
      const real w = weight == strain::element_weight::volume ? std::abs(dm.determinant()) / 6 : 1.0;
      sum += w * (average_gradients ? f : test::expected_green(f));
      wsum += w;
      ++count;
    }
    out.id.push_back(mesh.ids()[p]);
    out.elements.push_back(count);
    out.green.push_back(count == 0          ? mat3::Constant(std::nan(""))
                        : average_gradients ? test::expected_green(sum / wsum)
                                            : mat3(sum / wsum));
  }
  return out;
}

void require_close(const strain::particle_strain& a, const strain::particle_strain& b, real tol) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("particle " << a.id[i]);
    REQUIRE(a.id[i] == b.id[i]);
    REQUIRE(a.elements[i] == b.elements[i]);
    if (a.elements[i] == 0) {
      REQUIRE(a.green[i].array().isNaN().all());
      REQUIRE(b.green[i].array().isNaN().all());
    } else {
      REQUIRE((a.green[i] - b.green[i]).cwiseAbs().maxCoeff() <= tol);
    }
  }
}

}  // namespace

TEMPLATE_TEST_CASE("estimators agree with the brute-force definition", "[strain][estimators]",
                   strain::element_average, strain::gradient_average) {
  const auto p = test::random_packing(400, 1.0, 0.3, 21);
  const strain::delaunay_mesh mesh(p.id, p.centre);
  mat3 f = mat3::Identity();
  f(0, 2) = 0.05;
  f(2, 2) = 0.98;
  const auto cur = jiggle(p.centre, f, 0.1, 5);
  const bool gradients = std::is_same_v<TestType, strain::gradient_average>;
  for (const auto w : {strain::element_weight::unweighted, strain::element_weight::volume}) {
    TestType est;
    est.weight = w;
    const auto got = est.estimate(mesh, cur);
    require_close(got, oracle(mesh, p.centre, cur, gradients, w), 1e-12);
  }
  // Every particle of this packing has elements; counts sum to 4 per element.
  const auto got = TestType{}.estimate(mesh, cur);
  std::size_t total = 0;
  for (const auto c : got.elements) total += c;
  CHECK(total == 4 * mesh.num_elements());
  CHECK(got.num_flagged() == 0);
}

TEMPLATE_TEST_CASE("a particle without elements is flagged, not given zero strain", "[strain][estimators]",
                   strain::element_average, strain::gradient_average) {
  // Four points forming one sliver, which the filter drops: no particle has an element.
  const real eps = 0.01;
  const std::vector<vec3> x{{0, 0, eps}, {1, 0, -eps}, {1, 1, eps}, {0, 1, -eps}};
  const std::vector<particle_id> ids{4, 3, 2, 1};
  const strain::delaunay_mesh mesh(ids, x);  // the one cell is a sliver: dropped
  REQUIRE(mesh.num_elements() == 0);
  const auto s = TestType{}.estimate(mesh, x);
  REQUIRE(s.size() == 4);
  CHECK(s.num_flagged() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK_FALSE(s.has_strain(i));
    CHECK(s.elements[i] == 0);
    CHECK(s.green[i].array().isNaN().all());
  }
  CHECK(s.id == ids);
  CHECK_THROWS_AS(TestType{}.estimate(mesh, std::vector<vec3>(3, vec3::Zero())), config_error);

  // A strict limit on a packing: some particles lose all their elements, the others keep theirs.
  const auto p = test::random_packing(400, 1.0, 0.3, 21);
  const strain::delaunay_mesh strict(p.id, p.centre, {.max_aspect_ratio = 1.3});
  const auto cur = jiggle(p.centre, mat3::Identity() * 1.01, 0.05, 6);
  const auto got = TestType{}.estimate(strict, cur);
  CHECK(got.num_flagged() > 0);
  CHECK(got.num_flagged() < got.size());
  require_close(got,
                oracle(strict, p.centre, cur, std::is_same_v<TestType, strain::gradient_average>,
                       strain::element_weight::unweighted),
                1e-12);
}

TEMPLATE_TEST_CASE("rows shuffled between configurations give the same strain", "[strain][estimators]",
                   strain::element_average, strain::gradient_average) {
  const auto p = test::random_packing(500, 1.5e-3, 0.3, 99);
  mat3 f = test::rotation(vec3{0.3, -1, 0.2}, 0.4);
  f(0, 1) += 0.07;
  const auto cur = jiggle(p.centre, f, 1e-4, 8);
  const auto in_order = strain::compute_strain(p.id, p.centre, p.id, cur, TestType{});

  // Shuffle the current rows: matched by id, the result is identical bit for bit.
  std::vector<std::size_t> perm(p.id.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(1));
  std::vector<particle_id> ids;
  std::vector<vec3> x;
  for (const auto k : perm) {
    ids.push_back(p.id[k]);
    x.push_back(cur[k]);
  }
  const auto shuffled = strain::compute_strain(p.id, p.centre, ids, x, TestType{});
  require_close(in_order, shuffled, 0);

  // Shuffle the reference rows too: the result comes in the new reference order, but per id it
  // is the same (the Delaunay mesh does not depend on the insertion order).
  std::shuffle(perm.begin(), perm.end(), std::mt19937(2));
  std::vector<particle_id> ref_ids;
  std::vector<vec3> ref_x;
  for (const auto k : perm) {
    ref_ids.push_back(p.id[k]);
    ref_x.push_back(p.centre[k]);
  }
  const auto both = strain::compute_strain(ref_ids, ref_x, ids, x, TestType{});
  REQUIRE(both.size() == in_order.size());
  for (std::size_t r = 0; r < both.size(); ++r) {
    const std::size_t k = perm[r];
    REQUIRE(both.id[r] == in_order.id[k]);
    REQUIRE(both.elements[r] == in_order.elements[k]);
    REQUIRE((both.green[r] - in_order.green[k]).cwiseAbs().maxCoeff() < 1e-13);
  }

  // The snapshot overload reads id and position only.
  io::snapshot ref, now;
  ref.id = p.id;
  ref.position = p.centre;
  now.id = ids;
  now.position = x;
  require_close(strain::compute_strain(ref, now, TestType{}), in_order, 0);
}

TEST_CASE("compute_strain reports missing particles by id", "[strain][estimators]") {
  const auto p = test::random_packing(50, 1.0, 0.2, 4);
  auto ids = p.id;
  auto x = p.centre;
  ids.erase(ids.begin() + 10);
  x.erase(x.begin() + 10);
  try {
    (void)strain::compute_strain(p.id, p.centre, ids, x);
    FAIL("expected config_error");
  } catch (const config_error& e) {
    CHECK(std::string(e.what()).find(std::to_string(p.id[10])) != std::string::npos);
  }
}
