// SPDX-License-Identifier: MIT
// Umbrella of the geometry module.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/geometry/walls.hpp>
// IWYU pragma: end_exports
