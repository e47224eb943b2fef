// SPDX-License-Identifier: MIT
// Non-overlapping insertion of spheres into a vertical cylinder (the mould), layer by layer.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// Where and what to insert.
struct cylinder_fill_params {
  std::size_t count = 0;     ///< number of spheres
  real radius = 0;           ///< sphere radius [m] (the smallest, with radius_max)
  real radius_max = 0;       ///< 0: every sphere has `radius`; else uniform in [radius, radius_max] [m]
  real cylinder_radius = 0;  ///< inner radius of the mould [m]
  real centre_x = 0, centre_y = 0;  ///< axis of the mould [m]
  real z_bottom = 0;                ///< floor of the mould [m]
  real spacing = 1.05;              ///< lattice spacing / diameter [-], > 1: no initial overlap
  real jitter = 0.02;               ///< random offset / diameter [-], < (spacing - 1) / 2
  real speed = 0.0;                 ///< random initial speed scale [m/s]
  std::uint64_t seed = 1;           ///< random generator seed (the same seed, the same packing)
  material::material_id material = 0;
  std::uint32_t groups = storage::group_glass;
  std::int32_t species = 0;
};

/// Sphere positions on a square lattice of spacing `spacing * 2 r_max` inside the cylinder,
/// filled layer by layer from the floor up, each centre jittered at random; the lattice leaves
/// every pair and every centre-to-wall distance clear of contact. Throws config_error on
/// impossible parameters.
inline std::vector<storage::particle_init> fill_cylinder(const cylinder_fill_params& p) {
  const std::string who = "granulartriax::fill_cylinder: ";
  if (!(p.radius > 0) || !std::isfinite(p.radius)) throw config_error(who + "radius must be positive");
  if (p.radius_max != 0 && !(p.radius_max >= p.radius && std::isfinite(p.radius_max)))
    throw config_error(who + "radius_max must be 0 or at least radius, got " + std::to_string(p.radius_max) +
                       " m");
  const real r_max = p.radius_max > 0 ? p.radius_max : p.radius;
  if (!(p.spacing > 1))
    throw config_error(who + "spacing must exceed 1 (diameters), got " + std::to_string(p.spacing));
  if (!(p.jitter >= 0 && 2 * p.jitter < p.spacing - 1))
    throw config_error(who + "jitter must lie in [0, (spacing - 1) / 2), got " + std::to_string(p.jitter));
  const real d = 2 * r_max;
  const real a = p.spacing * d;
  const real reach = p.cylinder_radius - r_max - p.jitter * d;  // centres stay inside
  if (!(reach > 0)) throw config_error(who + "cylinder_radius must exceed the sphere radius");
  // The sites of one layer: lattice points within `reach` of the axis.
  std::vector<std::pair<real, real>> layer;
  const auto half = static_cast<int>(std::floor(reach / a));
  for (int ix = -half; ix <= half; ++ix)
    for (int iy = -half; iy <= half; ++iy) {
      const real x = ix * a, y = iy * a;
      if (x * x + y * y <= reach * reach) layer.emplace_back(x, y);
    }
  if (layer.empty()) throw config_error(who + "the cylinder is too narrow for one sphere");
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<real> u(-1, 1);
  std::vector<storage::particle_init> out;
  out.reserve(p.count);
  for (std::size_t k = 0; out.size() < p.count; ++k) {
    const real z = p.z_bottom + r_max + p.jitter * d + static_cast<real>(k) * a;
    for (const auto& [x, y] : layer) {
      if (out.size() == p.count) break;
      storage::particle_init s;
      s.position = vec3(p.centre_x + x + p.jitter * d * u(rng), p.centre_y + y + p.jitter * d * u(rng),
                        z + p.jitter * d * u(rng));
      s.velocity = p.speed * vec3(u(rng), u(rng), u(rng));
      s.radius =
          p.radius_max > p.radius ? p.radius + (p.radius_max - p.radius) * 0.5 * (1 + u(rng)) : p.radius;
      s.material = p.material;
      s.groups = p.groups;
      s.species = p.species;
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace granulartriax::triaxial
