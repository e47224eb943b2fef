// SPDX-License-Identifier: MIT
// The membrane stage (paper §2.2): the mould taken away and the flexible membrane of bonded
// particles built around the consolidated specimen, its end rings clamped to the platens.
#pragma once

#include <granulartriax/bond/attach.hpp>
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/membrane/build.hpp>
#include <granulartriax/membrane/concepts.hpp>
#include <granulartriax/membrane/platen_tie.hpp>
#include <granulartriax/membrane/specimen_extent.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/specimen.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace granulartriax::triaxial {

/// What the protocol keeps of the membrane it built.
struct built_membrane {
  std::vector<std::array<index_t, 3>> triangles;  ///< slots as built
  real ring_pitch = 0;                            ///< axial distance of the rings [m]
  real radius = 0;                                ///< of the membrane particles' centres [m]
  std::size_t particles = 0;
  std::size_t bonds = 0;
};

/// Removes the mould and builds the membrane of `Membrane` (the protocol's default: hexagonal close
/// packing) of radius-`particle_radius` [m] particles on the cylinder just outside the mould or the outermost
/// grain of specimen `sp`, whichever is larger, from the bottom platen to the top one; bonds it
/// with `law` into `bonds` and clamps its end rings to the platens `bottom` and `top`.
template <membrane::CylinderMembraneBuilder Membrane, class Sim, class BondLaw>
built_membrane build_membrane_around(Sim& sim, bond::bond_list& bonds, const BondLaw& law,
                                     const specimen_params& sp, real particle_radius,
                                     material::material_id membrane_material, std::size_t bottom,
                                     std::size_t top) {
  const membrane::specimen_extent e = membrane::measure_specimen(sim.particles(), sp.centre_x, sp.centre_y);
  const real rm = particle_radius;
  const real inner = std::max(sp.mould_radius, e.outer_radius);
  const real z0 = sim.plane(bottom).point.z(), z1 = sim.plane(top).point.z();
  sim.remove_cylinders();
  const Membrane builder = Membrane::around({.radius = inner + rm,
                                             .z_bottom = z0 + rm,
                                             .z_top = z1 - rm,
                                             .particle_radius = rm,
                                             .centre_x = sp.centre_x,
                                             .centre_y = sp.centre_y,
                                             .material = membrane_material,
                                             .species = membrane_species});
  const membrane::build_result b = membrane::build(sim, builder, bonds);
  built_membrane m{.triangles = builder.triangles(b.first),
                   .ring_pitch = builder.ring_pitch(),
                   .radius = inner + rm,
                   .particles = b.particles(),
                   .bonds = b.bonds};
  bond::attach(sim, bonds, law);
  membrane::tie_rings_to_platens(sim, bottom, top);
  return m;
}

}  // namespace granulartriax::triaxial
