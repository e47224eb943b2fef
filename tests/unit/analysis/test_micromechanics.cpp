// SPDX-License-Identifier: MIT
// Tests of analysis/micromechanics.hpp: Love stress of a loaded cubic lattice and of a random
// packing in equilibrium (against its boundary tractions), fabric of known normal sets, Thornton's
// coordination on hand-counted graphs, sliding fractions of a hand-made list, bad input rejected.
#include <granulartriax/analysis/micromechanics.hpp>
#include <granulartriax/core/error.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

using namespace granulartriax;
using analysis::interaction;
using analysis::interaction_kind;
using analysis::slip_state;
using analysis::wall_body;
using Catch::Matchers::Contains;

namespace {

/// A simple cubic lattice of n^3 spheres of radius R in contact (spacing 2R) filling [0, L]^3,
/// L = 2 R n. Every contact along x carries a compressive force G, along z one of F, along y
/// none; the walls at x = 0, L and z = 0, L carry G and F on the outer layers, so every particle
/// is in equilibrium. Particle (a, b, c) is index a + n (b + n c), of species 1 in the lower
/// half (c < n/2), 2 in the upper.
struct lattice {
  int n;
  real radius, f_z, g_x;
  std::vector<vec3> centre;
  std::vector<std::int32_t> species;
  std::vector<interaction> contacts;

  lattice(int n_, real r, real f, real g) : n(n_), radius(r), f_z(f), g_x(g) {
    const real l = 2 * r * n;
    auto idx = [&](int a, int b, int c) { return static_cast<index_t>(a + n * (b + n * c)); };
    for (int c = 0; c < n; ++c)
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
          centre.emplace_back(2 * r * (a + 0.5), 2 * r * (b + 0.5), 2 * r * (c + 0.5));
          species.push_back(2 * c < n ? 1 : 2);
        }
    const real load[3] = {g, 0, f};
    for (int c = 0; c < n; ++c)
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) {
          const index_t i = idx(a, b, c);
          const int at[3] = {a, b, c};
          for (int d = 0; d < 3; ++d) {
            const vec3 e = vec3::Unit(d);
            if (at[d] + 1 < n) {  // the neighbour in +e pushes i back along -e
              const index_t j = idx(a + (d == 0), b + (d == 1), c + (d == 2));
              contacts.push_back({i, j, centre[i] + r * e, -load[d] * e});
            }
            if (d == 1) continue;  // no walls across y
            if (at[d] == 0) contacts.push_back({i, wall_body, centre[i] - r * e, load[d] * e});
            if (at[d] == n - 1) contacts.push_back({i, wall_body, centre[i] + r * e, -load[d] * e});
          }
        }
    REQUIRE(std::abs(centre.back().z() + r - l) < 1e-15);
  }
  [[nodiscard]] analysis::particle_view view() const { return {centre, species}; }
  [[nodiscard]] real volume() const { return std::pow(2 * radius * n, 3); }
};

/// `k` points of a Fibonacci sphere: z at the midpoints of k equal bands, longitudes a golden
/// angle apart (nearly uniform on the unit sphere).
std::vector<vec3> fibonacci_sphere(int k) {
  std::vector<vec3> p;
  const real golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int m = 0; m < k; ++m) {
    const real z = 1 - (2 * m + 1) / static_cast<real>(k);
    const real s = std::sqrt(1 - z * z);
    p.emplace_back(s * std::cos(golden * m), s * std::sin(golden * m), z);
  }
  return p;
}

}  // namespace

TEST_CASE("micromechanics: stress state: p and q of a triaxial state, symmetric part kept apart",
          "[analysis][micromechanics]") {
  // Axisymmetric compression sigma_1 = 300 kPa (z), sigma_3 = 100 kPa: p = (300 + 2 100) / 3,
  // q = sigma_1 - sigma_3 = 200 kPa.
  const auto s = analysis::make_stress_state(vec3(100e3, 100e3, 300e3).asDiagonal());
  CHECK(s.mean == Approx(500e3 / 3));
  CHECK(s.deviatoric == Approx(200e3));
  // A pure shear tau in xy: p = 0, s:s = 2 tau^2, q = sqrt(3) tau.
  mat3 t = mat3::Zero();
  t(0, 1) = t(1, 0) = 50e3;
  const auto shear = analysis::make_stress_state(t);
  CHECK(shear.mean == Approx(0).margin(1e-9));
  CHECK(shear.deviatoric == Approx(std::sqrt(3.0) * 50e3));
}

TEST_CASE("micromechanics: Love stress of a compressed cubic lattice equals the wall force per area",
          "[analysis][micromechanics]") {
  const lattice g(4, 1e-3, 2.0, 0.5);  // n = 4, R = 1 mm, F = 2 N along z, G = 0.5 N along x
  // Each wall carries n^2 columns of one force over L^2 = (2 R n)^2: sigma_zz = F n^2 / L^2 =
  // F / (4 R^2) = 500 kPa, sigma_xx = G / (4 R^2) = 125 kPa, the rest 0. Compression positive.
  const real szz = 2.0 * 16 / std::pow(8e-3, 2), sxx = 0.5 * 16 / std::pow(8e-3, 2);
  REQUIRE(szz == Approx(500e3));
  const auto s = analysis::love_stress(g.view(), g.contacts, g.volume());
  CHECK(s.full(2, 2) == Approx(szz));
  CHECK(s.full(0, 0) == Approx(sxx));
  CHECK(s.full(2, 2) > 0);  // compression positive
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c || r == 1) CHECK(s.full(r, c) == Approx(0).margin(1e-9 * szz));
  CHECK(s.mean == Approx((szz + sxx) / 3));
  // Principal (sxx, 0, szz): q^2 = ((sxx - 0)^2 + (0 - szz)^2 + (szz - sxx)^2) / 2.
  CHECK(s.deviatoric == Approx(std::sqrt(sxx * sxx + szz * szz - sxx * szz)));

  // Tension is negative: the same lattice pulled apart.
  auto pulled = g.contacts;
  for (auto& c : pulled) c.force = -c.force;
  CHECK(analysis::love_stress(g.view(), pulled, g.volume()).full(2, 2) == Approx(-szz));
  // Without the walls the outer layers lose one of their two z contacts: a different, smaller value.
  CHECK(analysis::love_stress(g.view(), g.contacts, g.volume(), analysis::particle_contacts).full(2, 2) ==
        Approx(szz * 3 / 4));

  // Each species holds half the particles, each particle adding 2 R F / V to sigma_zz: half each.
  const auto parts = analysis::partial_stress_by_species(g.view(), g.contacts, g.volume());
  REQUIRE(parts.size() == 2);
  CHECK(parts[0].species == 1);
  CHECK(parts[1].species == 2);
  CHECK(parts[0].particles == 32);
  for (const auto& p : parts) {
    CHECK(p.stress.full(2, 2) == Approx(szz / 2));
    CHECK(p.stress.full(0, 0) == Approx(sxx / 2));
  }
  CHECK((parts[0].stress.full + parts[1].stress.full - s.full).norm() <= 1e-12 * szz);

  // The lattice's contacts point along the three axes in equal numbers: phi = I / 3. Only the z
  // contacts carry more than the mean normal force (F + G + 0) / 3: the strong network is e_z e_z.
  const auto phi = analysis::fabric(g.view(), g.contacts);
  CHECK(phi.contacts == 3 * 16 * 3);
  CHECK((phi.phi - mat3::Identity() / 3).norm() < 1e-15);
  const auto strong =
      analysis::fabric(g.view(), g.contacts, analysis::particle_contacts, analysis::force_network::strong);
  CHECK(strong.contacts == 48);
  CHECK(strong.phi(2, 2) == Approx(1));
  // Z = 2 N_c / N_p = 2 (3 n^2 (n - 1)) / n^3 = 4.5, no rattlers; the 4 n^2 wall contacts add 1.
  const auto z = analysis::coordination_number(g.view(), g.contacts);
  CHECK(z.mean() == Approx(4.5));
  CHECK(z.mechanical() == Approx(4.5));
  CHECK(analysis::coordination_number(g.view(), g.contacts, {true, false, true}).mean() == Approx(5.5));
}

TEST_CASE("micromechanics: Love stress in equilibrium depends only on the boundary tractions",
          "[analysis][micromechanics]") {
  // Random centres in a 10 mm box, random pair forces (equal and opposite by the convention: f on
  // i, -f on j) at random points between the centres; then each particle gets two wall contacts
  // near its surface whose forces cancel its net pair force. Internal contact terms cancel pair by
  // pair and sum_c f^c = 0 per particle, so the Love stress is -(1/V) sum_walls x^c (x) f^c.
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<real> u(0, 1), f(-1, 1);
  const std::size_t np = 60;
  std::vector<vec3> centre;
  for (std::size_t k = 0; k < np; ++k) centre.emplace_back(10e-3 * u(rng), 10e-3 * u(rng), 10e-3 * u(rng));
  std::vector<interaction> c;
  std::vector<vec3> net(np, vec3::Zero());
  for (int k = 0; k < 200; ++k) {
    const auto i = static_cast<index_t>(rng() % np), j = static_cast<index_t>(rng() % np);
    if (i == j) continue;
    const vec3 point =
        centre[i] + (0.3 + 0.4 * u(rng)) * (centre[j] - centre[i]) + 1e-4 * vec3(f(rng), f(rng), f(rng));
    const vec3 force(f(rng), f(rng), f(rng));
    c.push_back({i, j, point, force, k % 5 == 0 ? interaction_kind::bond : interaction_kind::contact});
    net[i] += force;
    net[j] -= force;
  }
  mat3 boundary = mat3::Zero();
  for (std::size_t k = 0; k < np; ++k) {
    const vec3 g(f(rng), f(rng), f(rng));
    const vec3 w[2] = {g, -net[k] - g};
    for (const vec3& force : w) {
      const vec3 point = centre[k] + 0.5e-3 * vec3(f(rng), f(rng), f(rng));
      c.push_back({static_cast<index_t>(k), wall_body, point, force});
      boundary += point * force.transpose();
    }
  }
  const real volume = 1e-6;  // [m^3]
  boundary /= -volume;
  const auto s = analysis::love_stress({centre, {}}, c, volume);
  CHECK((s.full - boundary).norm() <= 1e-12 * boundary.norm());
  // The moments do not balance, so the tensor is not symmetric; the symmetric part is kept apart.
  CHECK((s.full - s.full.transpose()).norm() > 1e-3 * s.full.norm());
  CHECK((s.symmetric - s.symmetric.transpose()).norm() == 0);
  // The sum of the per-particle moments is the same thing.
  mat3 m = mat3::Zero();
  for (const auto& x : analysis::particle_moments({centre, {}}, c)) m += x;
  CHECK((analysis::stress_from_moments(m, volume).full - s.full).norm() <= 1e-14 * s.full.norm());
  // Leaving the bonds out breaks the balance: the result must then differ.
  CHECK((analysis::love_stress({centre, {}}, c, volume, {true, false, true}).full - boundary).norm() >
        1e-3 * boundary.norm());
}

TEST_CASE("micromechanics: Love stress keeps the unsymmetric part of an unbalanced couple",
          "[analysis][micromechanics]") {
  // One particle, walls at +R e_x and -R e_x pushing T e_y and -T e_y: forces balance, moments
  // do not. M = (R e_x)(T e_y)^T + (-R e_x)(-T e_y)^T = 2 R T e_x e_y^T, so sigma_xy = -2 R T / V,
  // sigma_yx = 0, the symmetric part -R T / V in both, p = 0, q = sqrt(3) R T / V.
  const real r = 1e-3, t = 3, v = 1e-8;
  const std::vector<vec3> centre{vec3(1e-3, 2e-3, 3e-3)};
  const std::vector<interaction> c{{0, wall_body, centre[0] + vec3(r, 0, 0), vec3(0, t, 0)},
                                   {0, wall_body, centre[0] - vec3(r, 0, 0), vec3(0, -t, 0)}};
  const auto s = analysis::love_stress({centre, {}}, c, v);
  CHECK(s.full(0, 1) == Approx(-2 * r * t / v));
  CHECK(s.full(1, 0) == Approx(0).margin(1e-9));
  CHECK(s.symmetric(0, 1) == Approx(-r * t / v));
  CHECK(s.symmetric(1, 0) == Approx(-r * t / v));
  CHECK(s.mean == Approx(0).margin(1e-9));
  CHECK(s.deviatoric == Approx(std::sqrt(3.0) * r * t / v));
}

TEST_CASE("micromechanics: fabric of isotropic normal sets is I/3 with no anisotropy",
          "[analysis][micromechanics]") {
  // The 6 axis directions, as neighbours of particle 0: phi = I/3 exactly, a = 0.
  std::vector<vec3> centre{vec3::Zero()};
  std::vector<interaction> c;
  for (int d = 0; d < 3; ++d)
    for (const real sgn : {1.0, -1.0}) {
      centre.push_back(sgn * 2e-3 * vec3::Unit(d));
      c.push_back({0, static_cast<index_t>(centre.size() - 1), centre.back() / 2, vec3::Zero()});
    }
  const auto six = analysis::fabric({centre, {}}, c);
  CHECK(six.contacts == 6);
  CHECK((six.phi - mat3::Identity() / 3).norm() < 1e-15);
  CHECK(six.anisotropy_scalar < 1e-14);
  CHECK(six.principal(0) == Approx(1.0 / 3));
  CHECK(six.principal(2) == Approx(1.0 / 3));

  // 10000 Fibonacci points as wall contact points around one particle (normal to the point):
  // phi = I/3 to the set's quadrature error (the band midpoints give <z^2> = 1/3 - 1/(3 k^2)).
  const std::vector<vec3> one{vec3(1, 2, 3)};
  std::vector<interaction> w;
  for (const vec3& p : fibonacci_sphere(10000)) w.push_back({0, wall_body, one[0] + 1e-3 * p, vec3::Zero()});
  CHECK(analysis::fabric({one, {}}, w).contacts == 0);  // walls are left out by default
  const auto fib = analysis::fabric({one, {}}, w, analysis::all_interactions);
  CHECK(fib.contacts == 10000);
  CHECK((fib.phi - mat3::Identity() / 3).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(fib.anisotropy_scalar < 1e-5);
  CHECK(fib.phi.trace() == Approx(1));
}

TEST_CASE("micromechanics: fabric of contacts all along z and of strong and weak networks",
          "[analysis][micromechanics]") {
  // A column of particles touching along z (both orientations of n): phi = e_z e_z. Then
  // a = 15/2 (phi - I/3) = diag(-5/2, -5/2, 5), a:a = 25/4 + 25/4 + 25 = 75/2, and
  // sqrt(3/2 a:a) = sqrt(225/4) = 15/2 (= a_1 - a_3 = 5 + 5/2).
  std::vector<vec3> centre;
  for (int k = 0; k < 5; ++k) centre.emplace_back(0, 0, 2e-3 * k);
  std::vector<interaction> c;
  for (index_t k = 0; k + 1 < 5; ++k)
    c.push_back(k % 2 ? interaction{k + 1, k, vec3(0, 0, 2e-3 * k + 1e-3), vec3(0, 0, 1)}
                      : interaction{k, k + 1, vec3(0, 0, 2e-3 * k + 1e-3), vec3(0, 0, -1)});
  const auto z = analysis::fabric({centre, {}}, c);
  CHECK(z.phi(2, 2) == Approx(1));
  CHECK(z.phi.norm() == Approx(1));
  CHECK(z.anisotropy(0, 0) == Approx(-2.5));
  CHECK(z.anisotropy(2, 2) == Approx(5));
  CHECK(z.anisotropy_scalar == Approx(7.5));
  CHECK(z.principal(0) == Approx(1));
  CHECK(z.principal(1) == Approx(0).margin(1e-15));
  CHECK(std::abs(z.directions.col(0).z()) == Approx(1));

  // Around particle 0, compressive normal forces 1 (x), 2 (y), 3 (-x), 6 (z): mean 3. Strong
  // (f_n > 3): the z contact only. Weak (f_n <= 3): x twice and y once, phi = diag(2/3, 1/3, 0).
  const std::vector<vec3> star{vec3::Zero(), vec3(2, 0, 0), vec3(0, 2, 0), vec3(-2, 0, 0), vec3(0, 0, 2)};
  const real fn[4] = {1, 2, 3, 6};
  std::vector<interaction> s;
  for (index_t k = 1; k <= 4; ++k) s.push_back({0, k, star[k] / 2, -fn[k - 1] * star[k] / 2});
  const auto strong =
      analysis::fabric({star, {}}, s, analysis::particle_contacts, analysis::force_network::strong);
  CHECK(strong.contacts == 1);
  CHECK(strong.phi(2, 2) == Approx(1));
  const auto weak =
      analysis::fabric({star, {}}, s, analysis::particle_contacts, analysis::force_network::weak);
  CHECK(weak.contacts == 3);
  CHECK(weak.phi(0, 0) == Approx(2.0 / 3));
  CHECK(weak.phi(1, 1) == Approx(1.0 / 3));
  CHECK(weak.phi(2, 2) == Approx(0).margin(1e-15));
  // No contact taken: NaN, not zero.
  CHECK(std::isnan(analysis::fabric({star, {}}, {}).anisotropy_scalar));
}

TEST_CASE("micromechanics: Thornton's mechanical coordination number on hand-counted graphs",
          "[analysis][micromechanics]") {
  const std::vector<vec3> at{vec3(0, 0, 0), vec3(1, 0, 0), vec3(2, 0, 0), vec3(3, 0, 0), vec3(4, 0, 0)};
  auto pair = [&](index_t i, index_t j, interaction_kind kind = interaction_kind::contact) {
    return interaction{i, j, (at[i] + at[j]) / 2, vec3::Zero(), kind};
  };
  // A chain 0-1-2-3: N_c = 3, N_p = 4, contacts 1, 2, 2, 1. Z = 6/4; N_1 = 2: Z_m = (6 - 2)/(4 - 2) = 2.
  const std::vector<vec3> four(at.begin(), at.begin() + 4);
  const auto chain =
      analysis::coordination_number({four, {}}, std::vector{pair(0, 1), pair(1, 2), pair(2, 3)});
  CHECK(chain.particles == 4);
  CHECK(chain.contact_ends == 6);
  CHECK(chain.one_contact == 2);
  CHECK(chain.mean() == Approx(1.5));
  CHECK(chain.mechanical() == Approx(2));
  // A triangle 0-1-2 and a rattler 3: Z = 6/4, N_0 = 1: Z_m = 6/3 = 2.
  const std::vector<interaction> triangle{pair(0, 1), pair(1, 2), pair(2, 0)};
  const auto tri = analysis::coordination_number({four, {}}, triangle);
  CHECK(tri.no_contact == 1);
  CHECK(tri.mean() == Approx(1.5));
  CHECK(tri.mechanical() == Approx(2));
  // The triangle, particle 3 hanging on 0, rattler 4: contacts 3, 2, 2, 1, 0; Z = 8/5,
  // Z_m = (8 - 1)/(5 - 1 - 1) = 7/3. Species 7 = {0, 1, 2}: Z = Z_m = 7/3. Species 9 = {3, 4}:
  // Z = 1/2, and no particle left once the rattlers go: Z_m is NaN.
  auto c = triangle;
  c.push_back(pair(0, 3));
  const std::vector<std::int32_t> species{7, 7, 7, 9, 9};
  const auto all = analysis::coordination_number({at, species}, c);
  CHECK(all.mean() == Approx(1.6));
  CHECK(all.mechanical() == Approx(7.0 / 3));
  const auto by = analysis::coordination_by_species({at, species}, c);
  REQUIRE(by.size() == 2);
  CHECK(by[0].species == 7);
  CHECK(by[0].value.mean() == Approx(7.0 / 3));
  CHECK(by[0].value.mechanical() == Approx(7.0 / 3));
  CHECK(by[1].species == 9);
  CHECK(by[1].value.mean() == Approx(0.5));
  CHECK(std::isnan(by[1].value.mechanical()));
  // A bond 3-4 is not a contact by default; counted, the counts are 3, 2, 2, 2, 1: Z = 2, Z_m = 9/4.
  c.push_back(pair(3, 4, interaction_kind::bond));
  CHECK(analysis::coordination_number({at, species}, c).mean() == Approx(1.6));
  const auto bonded = analysis::coordination_number({at, species}, c, {true, true, false});
  CHECK(bonded.mean() == Approx(2));
  CHECK(bonded.mechanical() == Approx(9.0 / 4));
  CHECK(analysis::contact_counts({at, species}, c, {true, true, false}) ==
        std::vector<std::size_t>{3, 2, 2, 2, 1});
}

TEST_CASE("micromechanics: sliding fraction of a hand-made list", "[analysis][micromechanics]") {
  // Particle 0 at the origin with neighbours 2 mm away along +x, -x, +y, -y, +z, -z and (1,1,0);
  // forces on 0, compressive normal part 1 N. With mu = 0.5:
  //   0: f_t = 0.5 exactly            sliding (at the cap)
  //   1: f_t = 0.5 (1 - 1e-9)         sliding within the default tolerance 1e-6, not with 0
  //   2: f_t = 0.4                    sticking
  //   3: f_t = 0.4, flagged sliding   sliding
  //   4: f_t = 0.9, flagged sticking  sticking
  //   5: no force                     sticking
  //   6: a bond far over the cap      not a contact
  //   7: particle 1 on a wall, f_t / f_n = 0.5: sliding, taken only with the walls.
  const real d = 2e-3;
  const std::vector<vec3> at{vec3::Zero(),   vec3(d, 0, 0), vec3(-d, 0, 0), vec3(0, d, 0),
                             vec3(0, -d, 0), vec3(0, 0, d), vec3(0, 0, -d), vec3(d, d, 0) / std::sqrt(2.0)};
  const std::vector<interaction> c{
      {0, 1, at[1] / 2, vec3(-1, 0.5, 0)},
      {0, 2, at[2] / 2, vec3(1, 0, 0.5 * (1 - 1e-9))},
      {0, 3, at[3] / 2, vec3(0.4, -1, 0)},
      {0, 4, at[4] / 2, vec3(0.4, 1, 0), interaction_kind::contact, slip_state::sliding},
      {0, 5, at[5] / 2, vec3(0.9, 0, -1), interaction_kind::contact, slip_state::sticking},
      {0, 6, at[6] / 2, vec3::Zero()},
      {0, 7, at[7] / 2, vec3(5, -5, 1), interaction_kind::bond},
      {1, wall_body, at[1] + vec3(d / 2, 0, 0), vec3(-2, 0, 1)}};
  const analysis::particle_view p{at, {}};
  const auto s = analysis::sliding_contacts(p, c, {.friction = 0.5});
  CHECK(s.contacts == 6);
  CHECK(s.sliding == 3);
  CHECK(s.fraction() == Approx(0.5));
  CHECK(analysis::sliding_contacts(p, c, {.friction = 0.5, .relative_tolerance = 0}).sliding == 2);
  const auto walls = analysis::sliding_contacts(p, c, {.friction = 0.5}, analysis::all_interactions);
  CHECK(walls.contacts == 7);
  CHECK(walls.sliding == 4);
  // A larger mu leaves only the flagged one.
  CHECK(analysis::sliding_contacts(p, c, {.friction = 1}).sliding == 1);
  // Flags alone need no friction coefficient; an unflagged contact does.
  const std::vector<interaction> flagged{c[3], c[4]};
  CHECK(analysis::sliding_contacts(p, flagged, {}).fraction() == Approx(0.5));
  CHECK_THROWS_WITH(analysis::sliding_contacts(p, c, {}), Contains("interaction 0") && Contains("friction"));
  CHECK_THROWS_WITH(analysis::sliding_contacts(p, c, {.friction = -0.1}), Contains("friction"));
  CHECK_THROWS_WITH(analysis::sliding_contacts(p, c, {.friction = 0.5, .relative_tolerance = 1}),
                    Contains("relative_tolerance"));
  CHECK(std::isnan(analysis::sliding_contacts(p, {}, {}).fraction()));
}

TEST_CASE("micromechanics: bad input is rejected, naming the parameter and the interaction",
          "[analysis][micromechanics]") {
  const std::vector<vec3> at{vec3(0, 0, 0), vec3(2e-3, 0, 0), vec3(4e-3, 0, 0)};
  const std::vector<interaction> good{{0, 1, vec3(1e-3, 0, 0), vec3(-1, 0, 0)},
                                      {1, 2, vec3(3e-3, 0, 0), vec3(-1, 0, 0)},
                                      {2, wall_body, vec3(5e-3, 0, 0), vec3(-1, 0, 0)}};
  const analysis::particle_view p{at, {}};
  REQUIRE_NOTHROW(analysis::love_stress(p, good, 1e-9));

  auto bad = good;
  bad[2].j = 5;  // neither a particle nor wall_body
  CHECK_THROWS_WITH(analysis::love_stress(p, bad, 1e-9), Contains("interaction 2") && Contains("j = 5"));
  CHECK_THROWS_AS(analysis::fabric(p, bad), config_error);
  CHECK_THROWS_AS(analysis::coordination_number(p, bad), config_error);
  CHECK_THROWS_AS(analysis::sliding_contacts(p, bad, {.friction = 0.5}), config_error);
  bad = good;
  bad[1].i = 3;
  CHECK_THROWS_WITH(analysis::particle_moments(p, bad), Contains("interaction 1") && Contains("i = 3"));
  bad = good;
  bad[0].j = 0;
  CHECK_THROWS_WITH(analysis::love_stress(p, bad, 1e-9),
                    Contains("interaction 0") && Contains("same particle"));
  bad = good;
  bad[1].force.y() = std::numeric_limits<real>::quiet_NaN();
  CHECK_THROWS_WITH(analysis::love_stress(p, bad, 1e-9), Contains("interaction 1") && Contains("force"));
  bad = good;
  bad[2].point.z() = std::numeric_limits<real>::infinity();
  CHECK_THROWS_WITH(analysis::coordination_by_species(p, bad),
                    Contains("interaction 2") && Contains("point"));

  for (const real v :
       {0.0, -1e-9, std::numeric_limits<real>::quiet_NaN(), std::numeric_limits<real>::infinity()}) {
    CHECK_THROWS_WITH(analysis::love_stress(p, good, v), Contains("volume"));
    CHECK_THROWS_WITH(analysis::partial_stress_by_species(p, good, v), Contains("volume"));
    CHECK_THROWS_WITH(analysis::stress_from_moments(mat3::Zero(), v), Contains("volume"));
  }
  const std::vector<std::int32_t> two_species{1, 2};
  CHECK_THROWS_WITH(analysis::love_stress({at, two_species}, good, 1e-9), Contains("species"));
  std::vector<vec3> moved = at;
  moved[1].x() = std::numeric_limits<real>::quiet_NaN();
  CHECK_THROWS_WITH(analysis::fabric({moved, {}}, good), Contains("centre of particle 1"));
  // A wall contact at the particle's centre has no normal.
  bad = good;
  bad[2].point = at[2];
  CHECK_THROWS_WITH(analysis::fabric(p, bad, analysis::all_interactions), Contains("interaction 2"));
}
