// SPDX-License-Identifier: MIT
// Scalar and small vector types used throughout granulartriax (SI units everywhere).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <cstdint>

namespace granulartriax {

/// Floating-point type of the state (positions [m], velocities [m/s], forces [N], ...).
using real = double;
/// A 3-vector of `real`, e.g. a position [m] or a force [N].
using vec3 = Eigen::Matrix<real, 3, 1>;
/// A 3x3 matrix of `real`, e.g. a deformation gradient [-].
using mat3 = Eigen::Matrix<real, 3, 3>;
/// Index of a particle in the store (changes when the store is re-sorted).
using index_t = std::uint32_t;
/// Stable user id of a particle (never changes, survives re-sorting and restarts).
using particle_id = std::int64_t;

}  // namespace granulartriax
