// SPDX-License-Identifier: MIT
// Umbrella of the material module.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/material/presets.hpp>
// IWYU pragma: end_exports
