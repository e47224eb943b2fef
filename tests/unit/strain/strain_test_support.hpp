// SPDX-License-Identifier: MIT
// Helpers for the strain tests: a random packing of equal spheres and homogeneous deformations.
#pragma once

#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace granulartriax::test {

/// Centres and ids of a random packing of equal spheres.
struct packing {
  std::vector<particle_id> id;
  std::vector<vec3> centre;  ///< [m]
  real radius = 0;           ///< [m]
  real side = 0;             ///< edge of the cubic box [m]
};

/// Random sequential addition of `n` non-overlapping spheres of radius `r` in a cube, at solid
/// fraction `phi` (well below the RSA jamming limit 0.38), with a cell grid for the overlap test.
/// Ids are 1000 + 7 k, so that they are neither contiguous nor row numbers.
inline packing random_packing(std::size_t n, real r, real phi, std::uint64_t seed) {
  packing p;
  p.radius = r;
  p.side = std::cbrt(static_cast<real>(n) * 4.0 / 3.0 * 3.141592653589793 * r * r * r / phi);
  const real cell = 2 * r;
  const int m = static_cast<int>(std::floor(p.side / cell)) + 1;
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(m * m * m));
  auto cell_of = [&](real v) { return std::min(m - 1, static_cast<int>(v / cell)); };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> u(r, p.side - r);
  while (p.centre.size() < n) {
    const vec3 c{u(rng), u(rng), u(rng)};
    const int cx = cell_of(c.x()), cy = cell_of(c.y()), cz = cell_of(c.z());
    bool free = true;
    for (int i = std::max(0, cx - 1); free && i <= std::min(m - 1, cx + 1); ++i)
      for (int j = std::max(0, cy - 1); free && j <= std::min(m - 1, cy + 1); ++j)
        for (int k = std::max(0, cz - 1); free && k <= std::min(m - 1, cz + 1); ++k)
          for (const std::size_t q : grid[static_cast<std::size_t>((i * m + j) * m + k)])
            if ((p.centre[q] - c).squaredNorm() < 4 * r * r) {
              free = false;
              break;
            }
    if (!free) continue;
    grid[static_cast<std::size_t>((cx * m + cy) * m + cz)].push_back(p.centre.size());
    p.id.push_back(static_cast<particle_id>(1000 + 7 * p.centre.size()));
    p.centre.push_back(c);
  }
  return p;
}

/// Rotation by `angle` [rad] about the unit vector along `axis`.
inline mat3 rotation(const vec3& axis, real angle) {
  return Eigen::AngleAxis<real>(angle, axis.normalized()).toRotationMatrix();
}

/// x = F X for every point.
inline std::vector<vec3> deform(const std::vector<vec3>& x, const mat3& f) {
  std::vector<vec3> out;
  out.reserve(x.size());
  for (const auto& p : x) out.push_back(f * p);
  return out;
}

/// Green strain 1/2 (F^T F - I) written out by components, independently of the library.
inline mat3 expected_green(const mat3& f) {
  mat3 e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      real c = 0;
      for (int k = 0; k < 3; ++k) c += f(k, i) * f(k, j);
      e(i, j) = 0.5 * (c - (i == j ? 1.0 : 0.0));
    }
  return e;
}

}  // namespace granulartriax::test
