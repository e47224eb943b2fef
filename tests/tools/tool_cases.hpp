// SPDX-License-Identifier: MIT
// Inputs with known answers that several tool tests share: a homogeneously deformed packing
// (exact Green strain) and a membrane's contacts carrying a uniform pressure.
#pragma once

#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include "../unit/strain/strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace granulartriax::test_tool {

/// A random packing of two species (radius 1.5 mm: species 3; the others 2.5 mm: species 5)
/// with x = F X as the current configuration, written in another row order.
struct homogeneous_case {
  io::snapshot reference, current;
};

inline homogeneous_case homogeneous(const mat3& f, std::size_t n = 400) {
  const auto p = test::random_packing(n, 0.0015, 0.3, 7);
  homogeneous_case c;
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    c.reference.id.push_back(p.id[i]);
    c.reference.position.push_back(p.centre[i]);
    c.reference.species.push_back(i % 3 == 0 ? 5 : 3);
    c.reference.radius.push_back(i % 3 == 0 ? 0.0025 : 0.0015);
  }
  std::vector<std::size_t> order(p.id.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  for (const std::size_t i : order) {
    c.current.id.push_back(c.reference.id[i]);
    c.current.position.push_back(f * c.reference.position[i]);
    c.current.species.push_back(c.reference.species[i]);
    c.current.radius.push_back(c.reference.radius[i]);
  }
  return c;
}

/// A membrane (species 1) of one particle per contact on a cylinder of radius R + 0.5 mm around
/// (ax, ay), specimen particles (species 0) inside, and contacts at radius R carrying a uniform
/// pressure P: half of them listed membrane first (force on the membrane, outward), half
/// specimen first (force on the specimen, inward).
struct pressure_case {
  io::snapshot particles;
  io::contact_dump contacts;
};

inline pressure_case uniform_pressure(real R, real H, real P, int nt, int nz, real ax, real ay) {
  constexpr real pi = std::numbers::pi_v<real>;
  pressure_case c;
  const real dt = 2 * pi / nt, dz = H / nz;
  int k = 0;
  for (int b = 0; b < nz; ++b)
    for (int a = 0; a < nt; ++a, ++k) {
      const real t = (a + 0.5) * dt, z = (b + 0.5) * dz;
      const vec3 er{std::cos(t), std::sin(t), 0}, axis{ax, ay, z};
      const particle_id membrane = 100000 + k, specimen = k;
      c.particles.id.push_back(membrane);
      c.particles.position.push_back(axis + (R + 0.0005) * er);
      c.particles.radius.push_back(0.0005);
      c.particles.species.push_back(1);
      c.particles.id.push_back(specimen);
      c.particles.position.push_back(axis + (R - 0.0015) * er);
      c.particles.radius.push_back(0.0015);
      c.particles.species.push_back(0);
      const vec3 on_membrane = P * R * dt * dz * er;
      const bool membrane_first = k % 2 == 0;
      c.contacts.id_i.push_back(membrane_first ? membrane : specimen);
      c.contacts.id_j.push_back(membrane_first ? specimen : membrane);
      c.contacts.point.push_back(axis + R * er);
      c.contacts.force.push_back(membrane_first ? on_membrane : vec3(-on_membrane));
    }
  return c;
}

/// The number after `label` in `text`.
inline real number_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  REQUIRE(at != std::string::npos);
  return std::stod(text.substr(at + label.size()));
}

}  // namespace granulartriax::test_tool
