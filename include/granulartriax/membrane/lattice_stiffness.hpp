// SPDX-License-Identifier: MIT
// Plane-stress elastic constants of a hexagonal (triangular) lattice of bonds, and the stiffness
// of a strip of it (derivation in docs/membrane.md).
#pragma once

#include <granulartriax/bond/linear_bond.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <string>

namespace granulartriax::membrane {

/// In-plane elastic constants of a membrane, per unit thickness times thickness: forces per
/// unit length (a sheet of Young's modulus E and thickness t has youngs_thickness = E t).
struct lattice_moduli {
  real youngs_thickness = 0;  ///< E t [N/m]
  real poisson_ratio = 0;     ///< nu [-] (in-plane)
  real shear_thickness = 0;   ///< mu t = G t [N/m]
  real lame_thickness = 0;    ///< lambda t [N/m] (two-dimensional Lame constant)
};

/// Constants of the triangular lattice of equal bonds (each particle bonded to its six
/// neighbours) with normal stiffness k_n and tangential stiffness k_t [N/m], under a uniform
/// strain (affine and spin-free, which is the lattice's equilibrium): independent of the
/// spacing and isotropic,
///   lambda t = sqrt(3)/4 (k_n - k_t),  mu t = sqrt(3)/4 (k_n + k_t),
///   E t = 2 sqrt(3) k_n (k_n + k_t) / (3 k_n + k_t),  nu = (k_n - k_t) / (3 k_n + k_t).
/// k_t = 0 gives the central-force lattice, E t = 2 k_n / sqrt(3), nu = 1/3. The paper's bonds
/// (300, 150 N/m) give E t = 445.4 N/m, nu = 1/7. Throws config_error naming a stiffness out of
/// range (k_n > 0, k_t >= 0).
[[nodiscard]] inline lattice_moduli hexagonal_lattice_moduli(real k_n, real k_t) {
  bond::linear_bond{.normal_stiffness = k_n, .tangential_stiffness = k_t}.validate();
  const real s3 = std::sqrt(real(3));
  lattice_moduli m;
  m.lame_thickness = s3 / 4 * (k_n - k_t);
  m.shear_thickness = s3 / 4 * (k_n + k_t);
  m.youngs_thickness = 2 * s3 * k_n * (k_n + k_t) / (3 * k_n + k_t);
  m.poisson_ratio = (k_n - k_t) / (3 * k_n + k_t);
  return m;
}

/// The lattice constants of a linear bond law's stiffnesses (damping plays no part).
[[nodiscard]] inline lattice_moduli hexagonal_lattice_moduli(const bond::linear_bond& law) {
  return hexagonal_lattice_moduli(law.normal_stiffness, law.tangential_stiffness);
}

/// Stiffness of a strip pulled along its length, K = E t W / L [N/m] (uniaxial stress: the
/// long edges free). \param width W [m] \param length L between the grips [m]
[[nodiscard]] inline real strip_stiffness(const lattice_moduli& m, real width, real length) {
  if (!(width > 0) || !(length > 0) || !std::isfinite(width) || !std::isfinite(length))
    throw config_error("granulartriax::membrane::strip_stiffness: width and length must be positive, got " +
                       std::to_string(width) + " m and " + std::to_string(length) + " m");
  return m.youngs_thickness * width / length;
}

}  // namespace granulartriax::membrane
