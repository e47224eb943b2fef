// SPDX-License-Identifier: MIT
// The bond kernel with the law in its lane form, against the same kernel with the law one bond
// at a time (whose physics test_linear_bond.cpp checks): the same bits where the compiler fuses
// no multiply-add (the test preset), within rounding elsewhere.
#include <granulartriax/bond/bond_forces.hpp>
#include <granulartriax/bond/linear_bond.hpp>
#include <granulartriax/material/presets.hpp>

#include "bitwise.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

using namespace granulartriax;
using namespace granulartriax::bond;

namespace {

using granulartriax::test::bitwise;  // bit for bit without fused multiply-adds, to rounding with them

/// linear_bond without its lane form: the kernel then takes the one-at-a-time path.
struct scalar_linear_bond {
  linear_bond law;
  void validate() const { law.validate(); }
  [[nodiscard]] bond_result evaluate(const bond_geometry& g, const vec3& v, real dt, vec3& spring) const {
    return law.evaluate(g, v, dt, spring);
  }
};
static_assert(BondLaw<scalar_linear_bond> && !LaneBondLaw<scalar_linear_bond>);

/// A membrane-like lattice: particles of 0.5 mm on a jittered grid, bonded to their neighbours
/// within 0.75 mm (sides and diagonals), with random velocities and spins and springs of every
/// kind (zero, in the tangent plane, turned out of it, along the bond: nothing left to keep).
struct lattice {
  storage::particle_store store;
  bond_list bonds;
};

lattice make_lattice(std::mt19937_64& rng) {
  const auto paper = material::paper_table_1();
  std::uniform_real_distribution<real> u(-1, 1), u01(0, 1);
  lattice l;
  // 1,156 particles, about 4,400 bonds: above bond_forces' parallel_threshold, so that the
  // 2-thread case runs on two threads.
  const int side = 34;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      storage::particle_init p;
      p.radius = 0.25e-3;
      p.material = paper.membrane;
      p.position = vec3(a * 0.5e-3 + 2e-5 * u(rng), b * 0.5e-3 + 2e-5 * u(rng), 1e-5 * u(rng));
      p.velocity = vec3(u(rng), u(rng), u(rng)) * 0.01;
      p.angular_velocity = vec3(u(rng), u(rng), u(rng)) * 10;
      l.store.add(p, paper.table);
    }
  const auto n = static_cast<index_t>(l.store.size());
  for (index_t i = 0; i < n; ++i)
    for (index_t j = i + 1; j < n; ++j)
      if ((l.store.position(i) - l.store.position(j)).norm() < 0.75e-3)
        l.bonds.add(l.store, i, j, 0.5e-3 * (1 + 0.01 * u(rng)));
  // One long bond more if needed, so that the last bonds are left to the one-at-a-time tail.
  if (l.bonds.size() % lane_width == 0) l.bonds.add(l.store, 0, n - 1, 0.5e-3);
  real* spring = l.bonds.spring_data();
  const index_t* bi = l.bonds.first_data();
  const index_t* bj = l.bonds.second_data();
  for (std::size_t b = 0; b < l.bonds.size(); ++b) {
    const real kind = u01(rng);
    const vec3 normal = (l.store.position(bi[b]) - l.store.position(bj[b])).normalized();
    const vec3 s = kind < 0.1   ? vec3(vec3::Zero())
                   : kind < 0.2 ? vec3(normal * (1e-6 * u(rng)))
                                : vec3(vec3(u(rng), u(rng), kind < 0.8 ? 0.0 : u(rng)) * 1e-6);
    for (int c = 0; c < 3; ++c) spring[3 * b + static_cast<std::size_t>(c)] = s[c];
  }
  return l;
}

bool same(real a, real b, real scale) {
  return bitwise ? std::memcmp(&a, &b, sizeof(real)) == 0 : std::abs(a - b) <= 1e-9 * scale;
}

} // namespace

TEST_CASE("bond kernel: the lane form gives what one bond at a time gives", "[bond][lanes]") {
  std::mt19937_64 rng(5);
  const lattice start = make_lattice(rng);
  REQUIRE(start.bonds.size() > 8 * lane_width);
  REQUIRE(start.bonds.size() % lane_width != 0);  // and a tail one bond at a time
  REQUIRE(start.bonds.size() >= bond_forces<linear_bond>::parallel_threshold);

  linear_bond law;
  law.normal_damping = 1e-3;
  law.tangential_damping = 5e-4;
  for (const int threads : {1, 2}) {
    lattice lanes = start, scalar = start;
    for (auto* l : {&lanes, &scalar}) {
      l->store.force.fill_zero();
      l->store.torque.fill_zero();
    }
    bond_forces<linear_bond> kernel_lanes(law);
    bond_forces<scalar_linear_bond> kernel_scalar(scalar_linear_bond{law});
    const real dt = 1e-7;
    for (int step = 0; step < 3; ++step) {
      kernel_lanes.apply(lanes.store, lanes.bonds, dt, threads);
      kernel_scalar.apply(scalar.store, scalar.bonds, dt, threads);
    }
    real fmax = 0, tmax = 0;
    for (std::size_t i = 0; i < start.store.size(); ++i) {
      fmax = std::max(fmax, scalar.store.force(i).norm());
      tmax = std::max(tmax, scalar.store.torque(i).norm());
    }
    REQUIRE(fmax > 0);
    REQUIRE(tmax > 0);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < start.store.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        differ += !same(scalar.store.force(i)[c], lanes.store.force(i)[c], fmax);
        differ += !same(scalar.store.torque(i)[c], lanes.store.torque(i)[c], tmax);
      }
    for (std::size_t b = 0; b < start.bonds.size(); ++b)
      for (int c = 0; c < 3; ++c) differ += !same(scalar.bonds.spring(b)[c], lanes.bonds.spring(b)[c], 1e-6);
    INFO(threads << " threads, " << start.bonds.size() << " bonds: " << differ << " values differ");
    CHECK(differ == 0);
  }
}
