// SPDX-License-Identifier: MIT
// Umbrella of the integrate module.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/integrate/concepts.hpp>
#include <granulartriax/integrate/time_step.hpp>
#include <granulartriax/integrate/velocity_verlet.hpp>
// IWYU pragma: end_exports
