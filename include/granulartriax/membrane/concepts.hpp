// SPDX-License-Identifier: MIT
// The roles of a membrane builder, as C++20 concepts: any membrane, and the triaxial protocol's.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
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

/// Where the triaxial protocol asks for its membrane: a cylinder about a vertical axis, from the
/// bottom ring's centres to the top ring's. SI units.
struct membrane_cylinder {
  real radius = 0;                  ///< of the cylinder through the particle centres [m]
  real z_bottom = 0, z_top = 0;     ///< centre heights of the bottom and top rings [m]
  real particle_radius = 0;         ///< r_m [m]
  real centre_x = 0, centre_y = 0;  ///< the axis [m]
  material::material_id material = 0;
  std::int32_t species = 0;  ///< label written to snapshots
};

/// CylinderMembraneBuilder: a MembraneBuilder the triaxial protocol lays around its specimen.
/// Refines MembraneBuilder. Requirements:
///  - `B::around(const membrane_cylinder&) -> B`: the membrane on that cylinder (throws
///    config_error naming the parameter);
///  - `b.triangles(index_t first) -> std::vector<std::array<index_t, 3>>`: the membrane's
///    surface as triangles of store slots when its first particle sits at slot `first`, each
///    area vector (b - a) x (c - a) pointing away from the axis (what a pressure on the
///    membrane's own surface loads);
///  - `b.ring_pitch() -> real`: the axial distance between rings [m] (a wall spanning the free
///    membrane keeps half of it from the clamped end rings).
/// Models: hexagonal_membrane.
template <class B>
concept CylinderMembraneBuilder = MembraneBuilder<B> &&
    requires(const B b, const membrane_cylinder& c, index_t first) {
  { B::around(c) } -> std::same_as<B>;
  { b.triangles(first) } -> std::same_as<std::vector<std::array<index_t, 3>>>;
  { b.ring_pitch() } -> std::convertible_to<real>;
};

}  // namespace granulartriax::membrane
