// SPDX-License-Identifier: MIT
// Specimen builders: mono-disperse and layered (segregated) specimens, inserted without overlap
// into the mould, layer above layer (paper §2: 3 mm and 5 mm mono-disperse specimens, and
// specimens of two halves of different bead sizes).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// What `specimen_params::amount` measures.
enum class amount_basis {
  count,   ///< number of particles [-]
  mass,    ///< total mass [kg]
  height,  ///< settled height of the specimen [m], through an estimated packing fraction
};

/// One layer of a specimen, from the bottom up.
struct specimen_layer {
  real diameter = 3e-3;   ///< particle diameter [m]; with diameter_max, the smallest
  real diameter_max = 0;  ///< 0: mono-disperse; else diameters uniform in [diameter, diameter_max] [m]
  real share = 1;         ///< this layer's fraction of the amount (count, mass or height) [-]
};

/// A specimen: its layers and how much of it, and where it is inserted. SI units.
struct specimen_params {
  std::vector<specimen_layer> layers{specimen_layer{}};  ///< bottom to top; shares add up to 1
  amount_basis basis = amount_basis::height;
  /// The amount: a count, a mass [kg] or a settled height [m] (the paper: 80 mm).
  real amount = 0.08;
  /// Packing fraction assumed to turn a settled height into a particle count (0.6: a poured
  /// glass-bead packing is 0.58-0.62). The real height is whatever the pour gives; it is reported.
  real packing_fraction = 0.6;
  real mould_radius = 0.019;  ///< inner radius of the mould [m] (the paper's 38 mm specimens)
  real centre_x = 0, centre_y = 0;
  real z_bottom = 0;    ///< the floor (bottom platen) [m]
  real spacing = 1.08;  ///< insertion lattice spacing over the largest diameter [-]
  real jitter = 0.035;  ///< random offset over the largest diameter [-]
  real speed = 0.3;     ///< random initial speed scale [m/s] (breaks the lattice in the pour)
  std::uint64_t seed = 1;
  material::material_id material = 0;
};

/// How many particles of which size one layer gets.
struct layer_plan {
  std::size_t count = 0;
  real radius_min = 0, radius_max = 0;  ///< [m]
  real mean_volume = 0;                 ///< expected particle volume [m^3]
};

/// The most grains a specimen may have: a tenth of what a particle index (index_t) counts,
/// leaving room for the membrane.
inline constexpr real max_specimen_particles = 4.0e8;

/// Expected volume of a sphere whose diameter is uniform in [a, b] [m^3]: pi/6 E[d^3].
inline real mean_sphere_volume(real a, real b) {
  const real pi = std::numbers::pi_v<real>;
  if (b <= a) return pi / 6 * a * a * a;
  return pi / 6 * (b * b * b * b - a * a * a * a) / (4 * (b - a));
}

/// Validates `p` and turns its amount into a particle count per layer. Throws config_error
/// naming the parameter.
inline std::vector<layer_plan> plan_specimen(const specimen_params& p,
                                             const material::material_table& materials) {
  const std::string who = "granulartriax::triaxial::specimen: ";
  if (p.layers.empty()) throw config_error(who + "layers is empty: a specimen needs at least one layer");
  if (!(p.amount > 0) || !std::isfinite(p.amount))
    throw config_error(who + "amount must be positive, got " + std::to_string(p.amount));
  if (!(p.mould_radius > 0) || !std::isfinite(p.mould_radius))
    throw config_error(who + "mould_radius must be positive, got " + std::to_string(p.mould_radius) + " m");
  if (!(p.packing_fraction > 0 && p.packing_fraction < 0.75))
    throw config_error(who + "packing_fraction must lie in (0, 0.75), got " +
                       std::to_string(p.packing_fraction));
  if (p.material >= materials.size())
    throw config_error(who + "material " + std::to_string(p.material) + " is not defined");
  real shares = 0;
  for (std::size_t k = 0; k < p.layers.size(); ++k) {
    const specimen_layer& l = p.layers[k];
    const std::string at = who + "layer " + std::to_string(k + 1) + ": ";
    if (!(l.diameter > 0) || !std::isfinite(l.diameter))
      throw config_error(at + "diameter must be positive, got " + std::to_string(l.diameter) + " m");
    if (l.diameter_max != 0 && !(l.diameter_max >= l.diameter && std::isfinite(l.diameter_max)))
      throw config_error(at + "diameter_max must be 0 (mono-disperse) or at least diameter, got " +
                         std::to_string(l.diameter_max) + " m");
    if (!(l.share > 0) || !std::isfinite(l.share))
      throw config_error(at + "share must be positive, got " + std::to_string(l.share));
    if (std::max(l.diameter, l.diameter_max) >= p.mould_radius)
      throw config_error(at + "diameter " + std::to_string(std::max(l.diameter, l.diameter_max)) +
                         " m does not fit the mould of radius " + std::to_string(p.mould_radius) + " m");
    shares += l.share;
  }
  if (std::abs(shares - 1) > 1e-6)
    throw config_error(who + "the layers' shares add up to " + std::to_string(shares) + ", not 1");
  const real density = materials[p.material].density;
  const real area = std::numbers::pi_v<real> * p.mould_radius * p.mould_radius;
  std::vector<layer_plan> plan;
  real total = 0;
  for (std::size_t k = 0; k < p.layers.size(); ++k) {
    const specimen_layer& l = p.layers[k];
    layer_plan lp;
    lp.radius_min = l.diameter / 2;
    lp.radius_max = std::max(l.diameter, l.diameter_max) / 2;
    lp.mean_volume = mean_sphere_volume(l.diameter, std::max(l.diameter, l.diameter_max));
    real n = 0;
    switch (p.basis) {
    case amount_basis::count:
      n = l.share * p.amount;
      break;
    case amount_basis::mass:
      n = l.share * p.amount / (density * lp.mean_volume);
      break;
    case amount_basis::height:
      n = l.share * p.amount * area * p.packing_fraction / lp.mean_volume;
      break;
    }
    // Before the rounding: a count beyond the store's indices (a 1e12 amount, a 1e300 m mould)
    // is no specimen, and llround of it is undefined.
    total += n;
    if (!(total <= max_specimen_particles)) {
      char text[200];
      std::snprintf(text, sizeof text, "would get %.3g particles up to layer %zu from amount %.3g%s", total,
                    k + 1, p.amount, p.basis == amount_basis::count ? "" : " and mould_radius");
      throw config_error(who + text + ", more than the " +
                         std::to_string(static_cast<long long>(max_specimen_particles)) +
                         " a specimen may have");
    }
    lp.count = static_cast<std::size_t>(std::llround(n));
    if (lp.count == 0)
      throw config_error(who + "layer " + std::to_string(k + 1) + " gets no particle from amount " +
                         std::to_string(p.amount) + ": raise amount or the layer's share");
    plan.push_back(lp);
  }
  return plan;
}

/// The particles of the specimen, layer by layer from the bottom: each layer fills the mould on
/// its own insertion lattice above the one below (no overlap with the mould, the floor or each
/// other), so that after the pour the layers lie in the given order. species = layer index
/// (0 at the bottom); groups = group_glass.
inline std::vector<storage::particle_init> insert_specimen(const specimen_params& p,
                                                           const material::material_table& materials) {
  const std::vector<layer_plan> plan = plan_specimen(p, materials);
  std::vector<storage::particle_init> out;
  real z = p.z_bottom;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const auto layer =
        fill_cylinder({.count = plan[k].count,
                       .radius = plan[k].radius_min,
                       .radius_max = plan[k].radius_max > plan[k].radius_min ? plan[k].radius_max : 0,
                       .cylinder_radius = p.mould_radius,
                       .centre_x = p.centre_x,
                       .centre_y = p.centre_y,
                       .z_bottom = z,
                       .spacing = p.spacing,
                       .jitter = p.jitter,
                       .speed = p.speed,
                       .seed = p.seed + 7919 * k,
                       .material = p.material,
                       .groups = storage::group_glass,
                       .species = static_cast<std::int32_t>(k)});
    for (const auto& q : layer) {
      z = std::max(z, q.position.z() + plan[k].radius_max * (1 + 2 * p.jitter) + 1e-9);
      out.push_back(q);
    }
  }
  return out;
}

}  // namespace granulartriax::triaxial
