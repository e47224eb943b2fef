// SPDX-License-Identifier: MIT
// The slip rules (contact/tangential/slip_rules.hpp) on single steps whose outcome follows from
// Coulomb's law by hand, and on random states against what every rule promises: the spring only
// ever shortens, never turns against the slip, and the spring force, the whole force or both
// (as the rule says) stay within the Coulomb limit.
#include <granulartriax/contact/contact.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace granulartriax;
using namespace granulartriax::contact;

namespace {

template <class Rule>
vec3 apply(vec3& spring, const vec3& vt, double k, double eta, double cap) {
  return Rule::force(spring, vt, k, eta, cap);
}

// Lane l of `x` as a vec3.
vec3 lane_at(const lane3& x, std::size_t l) { return {x.x[l], x.y[l], x.z[l]}; }

}  // namespace

TEMPLATE_TEST_CASE("slip rules: below the Coulomb limit the force is -k xi - eta v and the spring stays",
                   "[contact][tangential]", elastic_cap, elastic_cap_damped_sticking,
                   total_cap_elastic_share) {
  vec3 spring(1e-8, 0, 0);
  const vec3 vt(1e-4, 0, 0);
  const double k = 1e6, eta = 10, cap = 0.5;  // |F| = 1e-2 + 1e-3 N, far below 0.5 N
  const vec3 f = apply<TestType>(spring, vt, k, eta, cap);
  CHECK(f.x() == Approx(-1.1e-2));
  CHECK(spring.x() == 1e-8);
}

TEST_CASE("slip rules: a spring beyond the limit is capped with the force along -xi",
          "[contact][tangential]") {
  const double k = 1e6, cap = 0.5;
  const vec3 vt(0.01, 0, 0);
  const double eta = 10;  // eta |v| = 0.1 N
  SECTION("elastic_cap: spring force capped at 0.5 N, the sum bounded by 0.5 N") {
    vec3 spring(2e-6, 0, 0);  // k xi = 2 N
    const vec3 f = apply<elastic_cap>(spring, vt, k, eta, cap);
    CHECK(spring.x() == Approx(cap / k));
    CHECK(f.x() == Approx(-cap));
  }
  SECTION("elastic_cap_damped_sticking (LIGGGHTS): capped spring, no damping while sliding") {
    vec3 spring(2e-6, 0, 0);
    const vec3 f = apply<elastic_cap_damped_sticking>(spring, vt, k, eta, cap);
    CHECK(spring.x() == Approx(cap / k));
    CHECK(f.x() == Approx(-cap));
  }
  SECTION("total_cap_elastic_share: the sum scaled to 0.5 N and the spring by the same ratio") {
    vec3 spring(2e-6, 0, 0);  // trial force 2.1 N, ratio 0.5 / 2.1
    const vec3 f = apply<total_cap_elastic_share>(spring, vt, k, eta, cap);
    CHECK(f.x() == Approx(-cap));
    CHECK(spring.x() == Approx(2e-6 * cap / 2.1));
  }
}

TEST_CASE("slip rules: at contact onset the damping alone exceeds the limit", "[contact][tangential]") {
  // The spring holds one step of slip, v dt; eta |v| = 2 N is four times the limit. Coulomb's law
  // allows 0.5 N against the slip; the spring must not be set so that it pushes along the slip.
  const vec3 vt(1, 0, 0);
  const double k = 1e5, eta = 2, cap = 0.5, dt = 1e-9;
  SECTION("elastic_cap: 0.5 N against the slip, the spring unchanged (its force 1e-4 N is below the limit)") {
    vec3 spring = vt * dt;
    const vec3 f = apply<elastic_cap>(spring, vt, k, eta, cap);
    CHECK(f.x() == Approx(-cap));
    CHECK(spring.x() == Approx(dt));
  }
  SECTION("elastic_cap_damped_sticking: the spring sticks, so LIGGGHTS adds the whole damping (2 N)") {
    vec3 spring = vt * dt;
    const vec3 f = apply<elastic_cap_damped_sticking>(spring, vt, k, eta, cap);
    CHECK(f.x() == Approx(-(eta + k * dt)));
  }
  SECTION("total_cap_elastic_share: 0.5 N, the spring shrunk by 0.5 / 2.0001 but still along the slip") {
    vec3 spring = vt * dt;
    const vec3 f = apply<total_cap_elastic_share>(spring, vt, k, eta, cap);
    CHECK(f.x() == Approx(-cap));
    CHECK(spring.x() == Approx(dt * cap / (eta + k * dt)));
    CHECK(spring.x() > 0);
  }
}

TEMPLATE_TEST_CASE("slip rules: on random states the spring force stays within the limit and along the slip, "
                   "and the lanes give the scalar results",
                   "[contact][tangential]", elastic_cap, elastic_cap_damped_sticking,
                   total_cap_elastic_share) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    lane3 sl, vl;
    lane kl, el, cl;
    vec3 springs[lane_width], vts[lane_width], forces[lane_width];
    for (std::size_t l = 0; l < lane_width; ++l) {
      springs[l] = vec3(u(rng), u(rng), u(rng)) * 1e-6;
      vts[l] = vec3(u(rng), u(rng), u(rng));
      double k = 1e6 * pos(rng), eta = 3 * pos(rng), cap = pos(rng);
      // The lanes a kernel pads a batch with (all zero), and a contact with no Coulomb limit:
      // where the masked arithmetic divides by zero, and nothing of it may leak.
      if (trial % 7 == 0 && l == 0) {
        springs[l] = vts[l] = vec3::Zero();
        k = eta = cap = 0;
      }
      if (trial % 5 == 0 && l == lane_width - 1) cap = 0;
      sl.x[l] = springs[l].x();
      sl.y[l] = springs[l].y();
      sl.z[l] = springs[l].z();
      vl.x[l] = vts[l].x();
      vl.y[l] = vts[l].y();
      vl.z[l] = vts[l].z();
      kl[l] = k;
      el[l] = eta;
      cl[l] = cap;
      const vec3 before = springs[l];
      forces[l] = TestType::force(springs[l], vts[l], k, eta, cap);
      // What the rule bounds is within the limit (to rounding) ...
      CHECK(springs[l].norm() <= before.norm());
      if (TestType::bounds_spring) CHECK(k * springs[l].norm() <= std::max(cap * (1 + 1e-12), 0.0));
      if (TestType::bounds_force) CHECK(forces[l].norm() <= cap * (1 + 1e-12));
      // ... and a rule only shortens the spring, never turns it.
      CHECK(springs[l].dot(before) >= 0);
      if (before.norm() > 0)
        CHECK((springs[l] - before.normalized() * springs[l].norm()).norm() <= 1e-12 * before.norm());
      CHECK(forces[l].allFinite());
      CHECK(springs[l].allFinite());
    }
    const lane3 fl = TestType::force(sl, vl, kl, el, cl);
    for (std::size_t l = 0; l < lane_width; ++l) {
#if defined(__FMA__) && !defined(GRANULARTRIAX_TEST_NO_CONTRACTION)
      // With fused multiply-adds the compiler may fuse the two forms differently: a few roundings.
      CHECK((lane_at(fl, l) - forces[l]).norm() <= 1e-12 * (forces[l].norm() + 1e-30));
      CHECK((lane_at(sl, l) - springs[l]).norm() <= 1e-12 * (springs[l].norm() + 1e-30));
#else
      // Without contracted multiply-adds each lane rounds as the scalar form does.
      CHECK(lane_at(fl, l) == forces[l]);
      CHECK(lane_at(sl, l) == springs[l]);
#endif
    }
  }
}
