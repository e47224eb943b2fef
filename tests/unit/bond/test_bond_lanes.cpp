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
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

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

/// With fused multiply-adds, the two forms round differently: a bond's force is some 64
/// operations of 2^-53 each, amplified up to 100 times where the stretch d - d0 cancels (rest
/// lengths within 1 % of the distance here), then summed over a particle's bonds and 3 steps:
/// 1e-12 of the largest value bounds it (measured: 7e-16).
constexpr real fused_tolerance = 1e-12;

bool same(real a, real b, real scale) {
  return bitwise ? std::memcmp(&a, &b, sizeof(real)) == 0 : std::abs(a - b) <= fused_tolerance * scale;
}

}  // namespace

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
    real worst_force = 0, worst_torque = 0, worst_spring = 0;  // relative to the scale
    for (std::size_t i = 0; i < start.store.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        differ += !same(scalar.store.force(i)[c], lanes.store.force(i)[c], fmax);
        differ += !same(scalar.store.torque(i)[c], lanes.store.torque(i)[c], tmax);
        worst_force =
            std::max(worst_force, std::abs(scalar.store.force(i)[c] - lanes.store.force(i)[c]) / fmax);
        worst_torque =
            std::max(worst_torque, std::abs(scalar.store.torque(i)[c] - lanes.store.torque(i)[c]) / tmax);
      }
    for (std::size_t b = 0; b < start.bonds.size(); ++b)
      for (int c = 0; c < 3; ++c) {
        differ += !same(scalar.bonds.spring(b)[c], lanes.bonds.spring(b)[c], 1e-6);
        worst_spring =
            std::max(worst_spring, std::abs(scalar.bonds.spring(b)[c] - lanes.bonds.spring(b)[c]) / 1e-6);
      }
    INFO(threads << " threads, " << start.bonds.size() << " bonds: " << differ
                 << " values differ; worst differences " << worst_force << " of the largest force, "
                 << worst_torque << " of the largest torque, " << worst_spring << " of 1 um of spring");
    CHECK(differ == 0);
  }
}

TEST_CASE("bond kernel: one thread and two give the same bits, in any order of calls",
          "[bond][lanes][threads]") {
  // One thread sums each particle's bonds as it goes. On several, thread k does the same over
  // the k-th range of bonds, and a particle with bonds in two ranges is summed in a second pass.
  // Every count must give every bit the same, calls on one kernel may switch between them (the
  // split into ranges follows), an OpenMP team smaller than asked must still do every range,
  // and a particle without a bond keeps its force as it was (-0 included).
  std::mt19937_64 rng(8);
  lattice start = make_lattice(rng);
  REQUIRE(start.bonds.size() >= bond_forces<linear_bond>::parallel_threshold);
  const auto paper = material::paper_table_1();
  for (int k = 0; k < 5; ++k) {
    storage::particle_init p;
    p.radius = 0.25e-3;
    p.material = paper.membrane;
    p.position = vec3(-1e-2 - 1e-3 * k, 0, 0);
    start.store.add(p, paper.table);
  }
  std::uniform_real_distribution<real> u(-1, 1);
  for (std::size_t i = 0; i < start.store.size(); ++i) {
    const bool negative_zero = i % 3 == 0 || i >= start.store.size() - 5;
    start.store.force.set(i,
                          negative_zero ? vec3(-0.0, -0.0, -0.0) : vec3(1e-3 * vec3(u(rng), u(rng), u(rng))));
    start.store.torque.set(i, negative_zero ? vec3(-0.0, -0.0, -0.0)
                                            : vec3(1e-9 * vec3(u(rng), u(rng), u(rng))));
  }
  linear_bond law;
  law.normal_damping = 1e-3;
  law.tangential_damping = 5e-4;
  const auto bits = [](const real* a, const real* b, std::size_t n) {
    return std::memcmp(a, b, n * sizeof(real)) == 0;
  };
  // Every force and torque of the store, every spring and every bond force of the list.
  const auto same_bits = [&](lattice& a, lattice& b) {  // (the lists' data() are not const)
    const std::size_t n = a.store.size(), nb = a.bonds.size();
    REQUIRE(b.store.size() == n);
    CHECK(bits(a.store.force.x.data(), b.store.force.x.data(), n));
    CHECK(bits(a.store.force.y.data(), b.store.force.y.data(), n));
    CHECK(bits(a.store.force.z.data(), b.store.force.z.data(), n));
    CHECK(bits(a.store.torque.x.data(), b.store.torque.x.data(), n));
    CHECK(bits(a.store.torque.y.data(), b.store.torque.y.data(), n));
    CHECK(bits(a.store.torque.z.data(), b.store.torque.z.data(), n));
    CHECK(bits(a.bonds.spring_data(), b.bonds.spring_data(), 3 * nb));
    CHECK(bits(a.bonds.force_data(), b.bonds.force_data(), 3 * nb));
  };
  // Three calls on one kernel, with these thread counts.
  const auto run = [&](const std::vector<int>& threads) {
    lattice l = start;
    bond_forces<linear_bond> kernel(law);
    for (const int t : threads) kernel.apply(l.store, l.bonds, 1e-7, t);
    return l;
  };
  lattice one = run({1, 1, 1});
  for (const auto& pattern :
       {std::vector<int>{2, 2, 2}, std::vector<int>{2, 1, 2}, std::vector<int>{1, 2, 1},
        std::vector<int>{3, 3, 3}, std::vector<int>{3, 2, 3}, std::vector<int>{5, 1, 4}}) {
    lattice other = run(pattern);
    INFO("threads per call: " << pattern[0] << ", " << pattern[1] << ", " << pattern[2]);
    same_bits(one, other);
  }
  // The particles without a bond kept their -0.
  for (std::size_t i = start.store.size() - 5; i < start.store.size(); ++i)
    CHECK(std::signbit(one.store.force.x[i]));
#ifdef _OPENMP
  {
    // Called inside a parallel region with nesting off, the kernel's region gets a team of
    // one thread however many it asks for: that thread must do every range. On one thread,
    // cheaply, also: 64 ranges, and as many ranges as vectors of bonds, so that most are empty
    // and a particle's bonds span several.
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
    const int vectors = static_cast<int>(start.bonds.size() / lane_width);
    for (const int t : {2, 64, vectors}) {
      lattice other = start;
      bond_forces<linear_bond> kernel(law);
      int outer = 0;
#pragma omp parallel num_threads(2)
      {
#pragma omp single
        {
          outer = omp_get_num_threads();
          for (int k = 0; k < 3; ++k) kernel.apply(other.store, other.bonds, 1e-7, t);
        }
      }
      INFO(t << " ranges on a team of one");
      REQUIRE(outer == 2);  // else the kernel's region was not nested, and had its threads
      same_bits(one, other);
    }
    omp_set_max_active_levels(levels);
  }
  {
    // A store that grows between calls on several threads: the ranges are split again (with
    // stale spare rows the sums would run past the store's; ASan sees it).
    const auto grow = [&](lattice& l) {
      storage::particle_init p;
      p.radius = 0.25e-3;
      p.material = paper.membrane;
      p.position = vec3(2e-2, 0, 0);
      l.store.add(p, paper.table);
    };
    const auto run_growing = [&](int t) {
      lattice l = start;
      bond_forces<linear_bond> kernel(law);
      kernel.apply(l.store, l.bonds, 1e-7, t);
      grow(l);
      kernel.apply(l.store, l.bonds, 1e-7, t);
      kernel.apply(l.store, l.bonds, 1e-7, t);
      return l;
    };
    lattice a = run_growing(1), b = run_growing(3);
    same_bits(a, b);
  }
#endif
}
