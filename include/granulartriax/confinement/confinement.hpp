// SPDX-License-Identifier: MIT
// Umbrella of the confinement module: the three confinement policies behind one concept.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/confinement/follower_pressure.hpp>
#include <granulartriax/confinement/imposed_force.hpp>
#include <granulartriax/confinement/radial_body_force.hpp>
#include <granulartriax/confinement/ramp.hpp>
#include <granulartriax/confinement/servo_cylinder.hpp>
// IWYU pragma: end_exports
