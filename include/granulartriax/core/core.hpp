// SPDX-License-Identifier: MIT
// Umbrella of the core module: types, errors, assertions, version, units.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/threads.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/core/version.hpp>
// IWYU pragma: end_exports
