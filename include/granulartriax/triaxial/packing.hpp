// SPDX-License-Identifier: MIT
// The packing fraction of a specimen in its mould (paper §2: "a packing density of 60 %"),
// overall and in the bulk away from the walls, where a wall's ordered, looser layer is left out.
#pragma once

#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace granulartriax::triaxial {

/// Volume of the particles of `s` over that of the mould of radius `R` [m] up to `height` [m].
[[nodiscard]] inline real packing_fraction_in(const storage::particle_store& s, real R, real height) {
  real volume = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    volume += 4.0 / 3.0 * std::numbers::pi_v<real> * std::pow(s.radius[i], 3);
  return volume / (std::numbers::pi_v<real> * R * R * height);
}

/// The bulk packing fraction of a specimen in a mould of radius `R` [m] around (centre_x,
/// centre_y) between platens at `z_bottom` and `z_top` [m]: the solid fraction of the cylinder
/// `margin` [m] inside the mould and both platens (analysis::packing_fraction, sampled at a
/// twentieth of the smallest diameter). 0 when the margin leaves no region, or one less than two
/// sample spacings across or high (a specimen only a few grains across: no bulk to speak of).
[[nodiscard]] inline real bulk_packing_fraction(const storage::particle_store& s, real centre_x,
                                                real centre_y, real R, real z_bottom, real z_top,
                                                real margin) {
  if (s.size() == 0) return 0;
  const real r_min = *std::min_element(s.radius.begin(), s.radius.end());
  const real spacing = r_min / 10;
  if (!(R - margin > 2 * spacing) || !(z_top - z_bottom - 2 * margin > 2 * spacing)) return 0;
  return analysis::packing_fraction(s,
                                    {.centre_x = centre_x,
                                     .centre_y = centre_y,
                                     .radius = R - margin,
                                     .z_min = z_bottom + margin,
                                     .z_max = z_top - margin},
                                    r_min / 10);
}

}  // namespace granulartriax::triaxial
