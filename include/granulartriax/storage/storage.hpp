// SPDX-License-Identifier: MIT
// Umbrella of the storage module.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/storage/aligned_vector.hpp>
#include <granulartriax/storage/particle_store.hpp>
// IWYU pragma: end_exports
