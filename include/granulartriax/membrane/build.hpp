// SPDX-License-Identifier: MIT
// membrane::build: adds a membrane builder's particles to a simulation and bonds them.
#pragma once

#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/membrane/concepts.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace granulartriax::membrane {

/// What build() added.
struct build_result {
  index_t first = 0;           ///< slot of the first membrane particle (until the next re-sort)
  index_t last = 0;            ///< one past the last slot
  std::size_t first_bond = 0;  ///< index of the first new bond in the bond list
  std::size_t bonds = 0;       ///< bonds formed
  [[nodiscard]] std::size_t particles() const noexcept { return last - first; }
};

/// Adds the membrane laid out by `builder` to `sim` and appends its bonds to `bonds`: the
/// particles whose centres lie within the builder's bond formation radius of each other, with
/// their distance at rest as rest length. Before anything is added: the builder checks the
/// specimen already in the simulation (config_error when the membrane does not enclose it or is
/// too coarse for it), and the bonds are formed on a scratch copy and must number exactly the
/// lattice's first-neighbour pairs (config_error naming bond_formation_factor otherwise). So on
/// an error the simulation and the list are left as they were.
/// The bonds act once the list is attached: bond::attach(sim, bonds, law).
template <class Sim, MembraneBuilder B>
build_result build(Sim& sim, const B& builder, bond::bond_list& bonds) {
  builder.check_specimen(static_cast<const Sim&>(sim).particles());
  const std::vector<storage::particle_init> ps = builder.particles();
  storage::particle_store scratch;
  scratch.reserve(ps.size());
  for (const auto& p : ps) scratch.add(p, sim.materials());
  bond::bond_list probe;
  const real factor = builder.bond_formation_factor();
  const std::size_t formed = probe.form_within(scratch, factor, 0, static_cast<index_t>(scratch.size()));
  if (formed != builder.expected_bonds())
    throw config_error(
        "granulartriax::membrane::build: bond_formation_factor " + std::to_string(factor) + " bonds " +
        std::to_string(formed) + " pairs, but the lattice has " + std::to_string(builder.expected_bonds()) +
        " first-neighbour pairs (a factor too small misses neighbours, too large bonds second neighbours)");
  build_result r;
  r.first = static_cast<index_t>(sim.particles().size());
  for (const auto& p : ps) sim.add_particle(p);
  r.last = static_cast<index_t>(sim.particles().size());
  r.first_bond = bonds.size();
  for (std::size_t b = 0; b < probe.size(); ++b)
    bonds.add(sim.particles(), r.first + probe.i(b), r.first + probe.j(b), probe.rest_length(b));
  r.bonds = probe.size();
  return r;
}

}  // namespace granulartriax::membrane
