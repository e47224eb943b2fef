// SPDX-License-Identifier: MIT
// The role of a membrane builder, as a C++20 concept.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <concepts>
#include <cstddef>
#include <vector>

namespace granulartriax::membrane {

/// MembraneBuilder: lays out the particles of a bonded membrane; membrane::build() adds them to
/// a simulation and bonds them.
/// Requirements:
///  - `b.particles() -> std::vector<storage::particle_init>`: the membrane's particles, flags
///    included (group_membrane, and group_fixed with a ring flag on clamped edges);
///  - `b.bond_formation_factor() -> real`: particles whose centres lie within
///    factor (r_i + r_j) are bonded;
///  - `b.expected_bonds() -> std::size_t`: the number of first-neighbour pairs of the lattice,
///    which the bonds formed must match (so a factor that misses or over-reaches is caught);
///  - `b.check_specimen(const storage::particle_store&)`: throws config_error when the membrane
///    cannot hold the specimen already in the store (it does not enclose it, its particles are
///    too coarse); a builder without a specimen does nothing.
/// Models: hexagonal_membrane, hexagonal_strip.
template <class B>
concept MembraneBuilder = requires(const B b, const storage::particle_store& s) {
  { b.particles() } -> std::same_as<std::vector<storage::particle_init>>;
  { b.bond_formation_factor() } -> std::convertible_to<real>;
  { b.expected_bonds() } -> std::convertible_to<std::size_t>;
  b.check_specimen(s);
};

} // namespace granulartriax::membrane
