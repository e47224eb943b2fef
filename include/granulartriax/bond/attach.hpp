// SPDX-License-Identifier: MIT
// bond::attach: installs a bond list and its law into a simulation (force hook + permute hook).
#pragma once

#include <granulartriax/bond/bond_forces.hpp>
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/bond/concepts.hpp>
#include <granulartriax/core/types.hpp>

#include <utility>
#include <vector>

namespace granulartriax::bond {

/// Makes the bonds of `bonds` act in `sim` with the law `law`, from the next force evaluation
/// on: a force hook evaluates them every step (after gravity and the body forces installed
/// before it, before the pair contacts, which act in addition), and a permute hook remaps their
/// slots whenever the simulation re-sorts its store. Bonds added to `bonds` later, and
/// particles added to `sim` later, are picked up automatically.
///
/// `bonds` is held by reference: it must outlive every later step of `sim` and must not be moved
/// meanwhile. Attach a list once (twice would double its forces). Throws config_error when the
/// law is invalid (naming the parameter) or a bond does not point at its particles.
/// \tparam Sim a simulation::simulation<...> (anything with particles(), time_step(), threads(),
///         add_force_hook and add_permute_hook)
/// \tparam Law a BondLaw
template <class Sim, BondLaw Law>
void attach(Sim& sim, bond_list& bonds, Law law) {
  bond_forces<Law> kernel(std::move(law));  // validates the law
  bonds.check(sim.particles());
  sim.add_force_hook([&bonds, kernel = std::move(kernel)](
                         Sim& s) mutable { kernel.apply(s.particles(), bonds, s.time_step(), s.threads()); },
                     "bonds");
  sim.add_permute_hook([&bonds](const std::vector<index_t>& new_to_old) { bonds.remap(new_to_old); });
}

}  // namespace granulartriax::bond
