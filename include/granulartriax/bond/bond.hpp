// SPDX-License-Identifier: MIT
// Umbrella of the bond module: bond list, linear bond law, bond kernel, attach to a simulation.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/bond/attach.hpp>
#include <granulartriax/bond/bond_forces.hpp>
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/bond/concepts.hpp>
#include <granulartriax/bond/linear_bond.hpp>
// IWYU pragma: end_exports
