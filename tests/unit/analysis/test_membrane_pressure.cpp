// SPDX-License-Identifier: MIT
// Tests of analysis/membrane_pressure.hpp: synthetic contacts carrying known pressure fields.
#include <granulartriax/analysis/membrane_pressure.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

using namespace granulartriax;
using analysis::membrane_pressure_options;
using analysis::reconstruct_membrane_pressure;

namespace {

constexpr real pi = std::numbers::pi_v<real>;

/// Contacts on the fine lattice of a membrane surface r = radius(z) about `axis`: `per_theta` x
/// `per_z` contacts per rectangle of the tiling in `o` (even numbers, so that the element edges,
/// at the rectangle centres, fall on lattice lines), each at the centre of its lattice cell and
/// carrying p(theta, z) times the cell's vector area dS = (r e_r - r r' e_z) dtheta dz: the force
/// of the pressure field p on the membrane.
struct synthetic_contacts {
  std::vector<vec3> point, force;
};

synthetic_contacts lattice(const membrane_pressure_options& o, real height, int per_theta, int per_z,
                           const std::function<real(real)>& radius, const std::function<real(real)>& slope,
                           const std::function<real(real, real)>& p) {
  synthetic_contacts c;
  const int nt = static_cast<int>(o.theta_bins) * per_theta, nz = static_cast<int>(o.z_bins) * per_z;
  const real dt = 2 * pi / nt, dz = height / nz;
  for (int b = 0; b < nz; ++b)
    for (int a = 0; a < nt; ++a) {
      const real t = o.theta_origin + (a + 0.5) * dt, z = (b + 0.5) * dz, r = radius(z);
      const vec3 er{std::cos(t), std::sin(t), 0};
      c.point.push_back(vec3{o.axis.x, o.axis.y, 0} + r * er + vec3{0, 0, z});
      c.force.push_back(p(t, z) * (r * er - r * slope(z) * vec3::UnitZ()) * dt * dz);
    }
  return c;
}

}  // namespace

TEST_CASE("uniform pressure on a cylinder is reconstructed within 1 %", "[analysis][membrane_pressure]") {
  const real R = 0.035, H = 0.08, P = 100e3;
  membrane_pressure_options o;
  o.theta_bins = 24;
  o.z_bins = 12;
  o.z_min = 0;
  o.z_max = H;
  const auto c = lattice(
      o, H, 4, 4, [&](real) { return R; }, [](real) { return 0.0; }, [&](real, real) { return P; });
  const auto m = reconstruct_membrane_pressure(c.point, c.force, o);
  REQUIRE(m.num_nodes() == 24 * 12);
  REQUIRE(m.num_elements() == 24 * 11);
  CHECK(m.empty_rectangles == 0);
  CHECK(m.contacts_total == c.point.size());
  CHECK(m.contacts_in_elements + m.contacts_in_end_strips == c.point.size());
  CHECK(m.contacts_in_end_strips == 2 * 24 * 4 * 2);  // two lattice rows at each end
  CHECK(m.mean_pressure == Approx(P).epsilon(0.01));
  CHECK(m.area_weighted_pressure == Approx(P).epsilon(0.01));
  CHECK(m.smooth_cylinder_pressure == Approx(P).epsilon(0.01));
  for (std::size_t e = 0; e < m.num_elements(); ++e) {
    CHECK(m.contacts[e] == 16);
    CHECK(m.pressure[e] == Approx(P).epsilon(0.01));
    // Area vector outwards, radial, at the element's mid azimuth.
    const real t = m.element_theta(e % 24);
    CHECK(m.area_vector[e].normalized().dot(vec3{std::cos(t), std::sin(t), 0}) == Approx(1).epsilon(1e-12));
  }
  for (const real r : m.node_radius) CHECK(r == Approx(R).epsilon(1e-12));
}

TEST_CASE("uniform pressure through a bumpy contact surface and random contact points",
          "[analysis][membrane_pressure]") {
  const real R = 0.035, H = 0.08, P = 100e3;
  membrane_pressure_options o;
  o.theta_bins = 24;
  o.z_bins = 10;
  o.axis = {0.004, -0.002};
  o.z_min = 0;
  o.z_max = H;
  std::mt19937_64 rng(17);
  SECTION("contact points scattered +-2 % about the radius") {
    std::uniform_real_distribution<real> u(-1, 1);
    auto c = lattice(
        o, H, 4, 4, [&](real) { return R; }, [](real) { return 0.0; }, [&](real, real) { return P; });
    for (auto& p : c.point) {
      const vec3 d = p - vec3{o.axis.x, o.axis.y, p.z()};
      p = vec3{o.axis.x, o.axis.y, p.z()} + d * (1 + 0.02 * u(rng));
    }
    const auto m = reconstruct_membrane_pressure(c.point, c.force, o);
    CHECK(m.mean_pressure == Approx(P).epsilon(0.01));
    for (const real p : m.pressure) CHECK(p == Approx(P).epsilon(0.02));
  }
  SECTION("contact points at random, each carrying an equal share of the force") {
    const std::size_t n = 40000;
    std::uniform_real_distribution<real> ut(0, 2 * pi), uz(0, H);
    std::vector<vec3> point, force;
    const real share = P * 2 * pi * R * H / static_cast<real>(n);
    for (std::size_t k = 0; k < n; ++k) {
      const real t = ut(rng), z = uz(rng);
      const vec3 er{std::cos(t), std::sin(t), 0};
      point.push_back(vec3{o.axis.x, o.axis.y, z} + R * er);
      force.push_back(share * er);
    }
    const auto m = reconstruct_membrane_pressure(point, force, o);
    CHECK(m.mean_pressure == Approx(P).epsilon(0.01));
    CHECK(m.area_weighted_pressure == Approx(P).epsilon(0.01));
  }
}

TEST_CASE("a non-uniform pressure P0 (1 + 0.3 cos theta)(1 + 0.2 (z/H - 1/2)) element by element",
          "[analysis][membrane_pressure]") {
  const real R = 0.03, H = 0.06, P0 = 80e3;
  membrane_pressure_options o;
  o.theta_bins = 24;
  o.z_bins = 8;
  o.axis = {-0.01, 0.02};
  o.theta_origin = 0.1;
  o.z_min = 0;
  o.z_max = H;
  auto field = [&](real t, real z) { return P0 * (1 + 0.3 * std::cos(t)) * (1 + 0.2 * (z / H - 0.5)); };
  const auto c = lattice(
      o, H, 6, 4, [&](real) { return R; }, [](real) { return 0.0; }, field);
  const auto m = reconstruct_membrane_pressure(c.point, c.force, o);
  REQUIRE(m.num_elements() == 24 * 7);
  const real h = pi / 24;  // half the angular width of an element
  for (std::size_t iz = 0; iz + 1 < 8; ++iz)
    for (std::size_t jt = 0; jt < 24; ++jt) {
      const std::size_t e = iz * 24 + jt;
      const real t = m.element_theta(jt), z = m.element_z(iz);
      // The exact force of the field on the curved strip [t - h, t + h] x [z - dz/2, z + dz/2],
      // along the element's (radial, mid-azimuth) normal, over the chord area 2 R sin(h) dz:
      //   p_e = P0 [1 + 0.15 cos t (sin 2h + 2h) / (2 sin h)] (1 + 0.2 (z/H - 1/2)).
      const real exact = P0 * (1 + 0.15 * std::cos(t) * (std::sin(2 * h) + 2 * h) / (2 * std::sin(h))) *
                         (1 + 0.2 * (z / H - 0.5));
      INFO("element " << e << " at theta " << t << ", z " << z);
      CHECK(m.pressure[e] == Approx(exact).epsilon(1e-3));
      CHECK(m.pressure[e] == Approx(field(t, z)).epsilon(5e-3));
    }
  // The mean of cos over a full turn vanishes: the average is P0.
  CHECK(m.mean_pressure == Approx(P0).epsilon(2e-3));
}

TEST_CASE("a bulging membrane under a uniform normal pressure", "[analysis][membrane_pressure]") {
  // r(z) = R (1 + 0.1 sin(pi z / H)): the elements tilt, their area vectors gain a z component,
  // and the force (normal to the surface) still gives P through every element.
  const real R = 0.035, H = 0.08, P = 100e3, b = 0.1;
  membrane_pressure_options o;
  o.theta_bins = 24;
  o.z_bins = 16;
  o.z_min = 0;
  o.z_max = H;
  auto radius = [&](real z) { return R * (1 + b * std::sin(pi * z / H)); };
  auto slope = [&](real z) { return R * b * pi / H * std::cos(pi * z / H); };
  const auto c = lattice(o, H, 4, 4, radius, slope, [&](real, real) { return P; });
  const auto m = reconstruct_membrane_pressure(c.point, c.force, o);
  for (std::size_t e = 0; e < m.num_elements(); ++e) CHECK(m.pressure[e] == Approx(P).epsilon(0.01));
  CHECK(m.mean_pressure == Approx(P).epsilon(0.01));
  // The tilted elements have a larger area than their projection on a cylinder.
  const auto& s = m.area_vector[0];
  CHECK(s.z() < 0);  // lower half bulges outwards as z grows: the normal points down and out
}

TEST_CASE("empty rectangles get an interpolated radius and are reported", "[analysis][membrane_pressure]") {
  const real R = 0.035, H = 0.08, P = 100e3;
  membrane_pressure_options o;
  o.theta_bins = 12;
  o.z_bins = 6;
  o.z_min = 0;
  o.z_max = H;
  const auto full = lattice(
      o, H, 2, 2, [&](real) { return R; }, [](real) { return 0.0; }, [&](real, real) { return P; });
  // Drop the contacts of rectangle (iz = 2, jt = 5), and those of the whole row iz = 4.
  std::vector<vec3> point, force;
  const real dz = H / 6, dt = 2 * pi / 12;
  for (std::size_t k = 0; k < full.point.size(); ++k) {
    const auto iz = static_cast<int>(full.point[k].z() / dz);
    const auto jt = static_cast<int>(o.axis.azimuth(full.point[k]) / dt);
    if ((iz == 2 && jt == 5) || iz == 4) continue;
    point.push_back(full.point[k]);
    force.push_back(full.force[k]);
  }
  const auto m = reconstruct_membrane_pressure(point, force, o);
  CHECK(m.empty_rectangles == 1 + 12);
  CHECK(m.node_contacts[2 * 12 + 5] == 0);
  for (const real r : m.node_radius) CHECK(r == Approx(R).epsilon(1e-12));
  // An element without contacts transmits no force: its pressure is a true 0, not a gap.
  std::size_t zero = 0;
  for (std::size_t e = 0; e < m.num_elements(); ++e) zero += m.contacts[e] == 0 ? 1 : 0;
  CHECK(zero == 0);  // every element still holds the contacts of its other quarters
  CHECK(m.pressure[2 * 12 + 5] == Approx(0.75 * P).epsilon(0.01));  // one quarter of its area lost
}

TEST_CASE("empty-rectangle interpolation is linear in theta and in z", "[analysis][membrane_pressure]") {
  // A row with two filled rectangles at columns 0 (r = 1) and 3 (r = 4) out of 6: columns 1, 2
  // get 2, 3; columns 4, 5 (from 4 back to 1 across the seam) get 3, 2. Row 1 empty: the mean of
  // rows 0 and 2.
  std::vector<real> r(6 * 3, 0);
  std::vector<std::uint32_t> count(6 * 3, 0);
  r[0] = 1;
  r[3] = 4;
  count[0] = count[3] = 1;
  for (std::size_t j = 0; j < 6; ++j) {
    r[12 + j] = 10;
    count[12 + j] = 1;
  }
  analysis::detail::fill_empty_rectangles(r, count, 6, 3);
  const std::vector<real> row0{1, 2, 3, 4, 3, 2};
  for (std::size_t j = 0; j < 6; ++j) {
    CHECK(r[j] == Approx(row0[j]));
    CHECK(r[6 + j] == Approx((row0[j] + 10) / 2));
  }
}

TEST_CASE("contacts outside the tiled height and the default height", "[analysis][membrane_pressure]") {
  const std::vector<vec3> point{
      {0.01, 0, 0.0}, {0, 0.01, 0.01}, {-0.01, 0, 0.02}, {0, -0.01, 0.03}, {0.01, 0, 0.5}};
  const std::vector<vec3> force{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}};
  membrane_pressure_options o;
  o.theta_bins = 4;
  o.z_bins = 2;
  o.z_max = 0.04;
  const auto m = reconstruct_membrane_pressure(point, force, o);
  CHECK(m.z_min == 0.0);  // the lowest contact
  CHECK(m.contacts_out_of_range == 1);
  CHECK(m.contacts_in_elements + m.contacts_in_end_strips == 4);
}

TEST_CASE("reconstruct_membrane_pressure rejects bad input", "[analysis][membrane_pressure]") {
  const std::vector<vec3> p{{0.01, 0, 0}, {0, 0.01, 1}}, f{{1, 0, 0}, {0, 1, 0}};
  membrane_pressure_options o;
  CHECK_THROWS_AS(reconstruct_membrane_pressure(p, std::vector<vec3>{f[0]}, o), config_error);
  o.theta_bins = 2;
  CHECK_THROWS_WITH(reconstruct_membrane_pressure(p, f, o), Catch::Contains("theta_bins"));
  o.theta_bins = 8;
  o.z_bins = 1;
  CHECK_THROWS_WITH(reconstruct_membrane_pressure(p, f, o), Catch::Contains("z_bins"));
  o.z_bins = 4;
  CHECK_THROWS_WITH(reconstruct_membrane_pressure(std::vector<vec3>{}, std::vector<vec3>{}, o),
                    Catch::Contains("empty"));
  CHECK_THROWS_WITH(reconstruct_membrane_pressure(std::vector<vec3>{p[0]}, std::vector<vec3>{f[0]}, o),
                    Catch::Contains("empty"));
  o.z_min = 2;
  o.z_max = 3;
  CHECK_THROWS_WITH(reconstruct_membrane_pressure(p, f, o), Catch::Contains("no contact point"));
  o.z_min.reset();
  o.z_max.reset();
  const std::vector<vec3> bad{{0.01, 0, 0}, {0, NAN, 1}};
  CHECK_THROWS_WITH(reconstruct_membrane_pressure(bad, f, o), Catch::Contains("non-finite"));
}
