// SPDX-License-Identifier: MIT
// Umbrella of the neighbour module.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/neighbour/brute_force.hpp>
#include <granulartriax/neighbour/cell_grid.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
// IWYU pragma: end_exports
