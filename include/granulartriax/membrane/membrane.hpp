// SPDX-License-Identifier: MIT
// Umbrella of the membrane module: hexagonal membrane and strip builders, build(), platen ties,
// the lattice's plane-stress stiffness and the strip tensile test (which runs a simulation).
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/membrane/build.hpp>
#include <granulartriax/membrane/concepts.hpp>
#include <granulartriax/membrane/hexagonal_membrane.hpp>
#include <granulartriax/membrane/hexagonal_strip.hpp>
#include <granulartriax/membrane/lattice_stiffness.hpp>
#include <granulartriax/membrane/platen_tie.hpp>
#include <granulartriax/membrane/specimen_extent.hpp>
#include <granulartriax/membrane/strip_tensile.hpp>
// IWYU pragma: end_exports
