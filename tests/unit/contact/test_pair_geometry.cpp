// SPDX-License-Identifier: MIT
// The geometry of a pair contact: against its definitions, and its lane form against its scalar form.
#include <granulartriax/contact/pair_geometry.hpp>

#include <catch2/catch.hpp>

#include "bitwise.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

using namespace granulartriax;
using namespace granulartriax::contact;

namespace {

kernel_particle particle(const vec3& x, real r, real m, const vec3& v, const vec3& w) {
  kernel_particle p{};
  p.position = x;
  p.radius = r;
  p.velocity = v;
  p.inv_mass = 1 / m;
  p.angular_velocity = w;
  return p;
}

bool same_bits(real a, real b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_CASE("pair geometry: normal, overlap, R*, m*, levers and v_rel as defined", "[contact][geometry]") {
  const kernel_particle a = particle(vec3(0.1, 0.2, 0.3), 0.0015, 3.5e-5, vec3(1, -2, 0.5), vec3(10, 0, -30));
  const vec3 n0 = vec3(1, 2, -2).normalized();
  const real d0 = 0.0015 + 0.001 - 2e-6;
  const kernel_particle b =
      particle(a.position - d0 * n0, 0.001, 1.1e-5, vec3(-0.5, 0.25, 0), vec3(0, 40, 5));
  vec3 dx;
  real d2 = 0, sum = 0;
  REQUIRE(touching(a, b, dx, d2, sum));
  vec3 v_rel;
  const contact_geometry g = pair_geometry(a, b, dx, d2, sum, v_rel);
  const real d = dx.norm();
  CHECK((g.normal - dx / d).norm() < 1e-15);
  CHECK(g.overlap == Approx(2e-6).epsilon(1e-9));
  CHECK(g.radius == Approx(0.0015 * 0.001 / 0.0025).epsilon(1e-15));
  CHECK(g.mass == Approx(1 / (1 / 3.5e-5 + 1 / 1.1e-5)).epsilon(1e-15));
  CHECK(g.lever_i == Approx(0.0015 - 1e-6).epsilon(1e-12));  // delta carries the positions' rounding
  CHECK(g.lever_j == Approx(0.001 - 1e-6).epsilon(1e-12));
  // v_i + omega_i x (-l_i n) - (v_j + omega_j x (l_j n)): the two surfaces at the contact point.
  const vec3 want = a.velocity + a.angular_velocity.cross(-g.lever_i * g.normal) - b.velocity -
                    b.angular_velocity.cross(g.lever_j * g.normal);
  CHECK((v_rel - want).norm() < 1e-14 * want.norm());
  CHECK(contact_point(a.position, g).isApprox(a.position - (0.0015 - 1e-6) * n0, 1e-15));

  // Apart: not touching; a NaN distance counts as touching, for the fault check downstream.
  const kernel_particle far =
      particle(a.position + vec3(0.01, 0, 0), 0.001, 1e-5, vec3::Zero(), vec3::Zero());
  CHECK_FALSE(touching(a, far, dx, d2, sum));
  const kernel_particle lost = particle(vec3(NAN, 0, 0), 0.001, 1e-5, vec3::Zero(), vec3::Zero());
  CHECK(touching(a, lost, dx, d2, sum));
}

TEST_CASE("pair geometry: the lane form gives the scalar form's values in every lane",
          "[contact][geometry][lanes]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(-1, 1);
  std::uniform_real_distribution<real> radius(5e-4, 2.5e-3), mass(1e-6, 1e-4);
  for (int trial = 0; trial < 16; ++trial) {
    alignas(64) std::array<real, lane_width> dx[3], dv[3], wi[3], wj[3], d2, sum, ri, rj, ims;
    std::array<contact_geometry, lane_width> want{};
    std::array<vec3, lane_width> want_v{};
    for (std::size_t l = 0; l < lane_width; ++l) {
      const kernel_particle a = particle(vec3(u(rng), u(rng), u(rng)) * 1e-2, radius(rng), mass(rng),
                                         vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng)) * 100);
      const vec3 n = vec3(u(rng), u(rng), u(rng)).normalized();
      const real r_b = radius(rng);
      const kernel_particle b =
          particle(a.position - (a.radius + r_b) * (1 - 1e-3 * (u(rng) + 1)) * n, r_b, mass(rng),
                   vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng)) * 100);
      vec3 x;
      REQUIRE(touching(a, b, x, d2[l], sum[l]));
      want[l] = pair_geometry(a, b, x, d2[l], sum[l], want_v[l]);
      ri[l] = a.radius;
      rj[l] = b.radius;
      ims[l] = a.inv_mass + b.inv_mass;
      for (int c = 0; c < 3; ++c) {
        dx[c][l] = x[c];
        dv[c][l] = a.velocity[c] - b.velocity[c];
        wi[c][l] = a.angular_velocity[c];
        wj[c][l] = b.angular_velocity[c];
      }
    }
    const auto ld = [](const std::array<real, lane_width>& v) { return load_lanes(v.data()); };
    const auto ld3 = [&](const std::array<real, lane_width>(&v)[3]) {
      return lane3{ld(v[0]), ld(v[1]), ld(v[2])};
    };
    lane3 v_rel;
    const geometry_lanes g =
        pair_geometry(ld3(dx), ld(d2), ld(sum), ld(ri), ld(rj), ld(ims), ld3(dv), ld3(wi), ld3(wj), v_rel);
    for (std::size_t l = 0; l < lane_width; ++l) {
      const real got[] = {g.normal.x[l], g.normal.y[l], g.normal.z[l], g.overlap[l], g.radius[l], g.mass[l],
                          g.lever_i[l],  g.lever_j[l],  v_rel.x[l],    v_rel.y[l],   v_rel.z[l]};
      const contact_geometry& s = want[l];
      const real expect[] = {s.normal.x(), s.normal.y(), s.normal.z(),  s.overlap,     s.radius,     s.mass,
                             s.lever_i,    s.lever_j,    want_v[l].x(), want_v[l].y(), want_v[l].z()};
      for (std::size_t q = 0; q < std::size(got); ++q) {
        if constexpr (test::bitwise)
          CHECK(same_bits(got[q], expect[q]));
        else
          CHECK(got[q] == Approx(expect[q]).epsilon(1e-12).margin(1e-15));
      }
    }
  }
}
