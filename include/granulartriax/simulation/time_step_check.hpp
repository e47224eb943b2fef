// SPDX-License-Identifier: MIT
// The time-step check a simulation makes before it runs: refused above the stability limit,
// warned about where the restitution is off (docs/contact-model.md).
#pragma once

#include <granulartriax/core/engineering.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/integrate/time_step.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/simulation/params.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace granulartriax::simulation {

/// Above this fraction of the smallest Rayleigh step, the check warns that the restitution is off
/// (the largest error measured by integrate::restitution_error: about 1 % for glass at e = 0.7,
/// 2.5 % at e = 0.5, 5 % at e = 0.3 there) [-].
inline constexpr real restitution_warning_fraction = 0.3;

/// Smallest Rayleigh step over the particles [s] (integrate::rayleigh_time_step).
[[nodiscard]] inline real rayleigh_time_step(const storage::particle_store& s,
                                             const material::material_table& m) {
  real best = std::numeric_limits<real>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& mat = m[s.material[i]];
    best = std::min(
        best, integrate::rayleigh_time_step(s.radius[i], mat.youngs_modulus, mat.poisson_ratio, mat.density));
  }
  return best;
}

/// Refuses (config_error) a time step above max_time_step_fraction of the smallest Rayleigh step,
/// and warns (a text added to `warnings` unless there already) above restitution_warning_fraction
/// of it with how far off the restitution is: integrate::restitution_error for every pair of
/// materials present whose restitution is set below 1, for the smallest particle of each, the
/// worst of them quoted. The particle named is the one of smallest id among equal steps, so that
/// it does not depend on the store's order.
inline void check_time_step(const storage::particle_store& s, const material::material_table& materials_table,
                            const simulation_params& params, std::vector<std::string>& warnings) {
  std::size_t worst = 0;
  real best = std::numeric_limits<real>::infinity();
  const std::size_t materials = materials_table.size();
  std::vector<std::size_t> smallest(materials, s.size());  // per material, its smallest particle
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = s.material[i];
    const auto& m = materials_table[k];
    const real t = integrate::rayleigh_time_step(s.radius[i], m.youngs_modulus, m.poisson_ratio, m.density);
    if (t < best || (t == best && s.id[i] < s.id[worst])) {
      best = t;
      worst = i;
    }
    if (smallest[k] == s.size() || s.radius[i] < s.radius[smallest[k]]) smallest[k] = i;
  }
  if (s.size() == 0) return;
  const real dt = params.time_step;
  // Enough digits to tell the fraction from a limit it is close to.
  const auto fraction_text = [&](real limit) {
    const real f = dt / best;
    int digits = 3;
    while (digits < 12 && significant(f, digits) == significant(limit, digits)) ++digits;
    return significant(f, digits);
  };
  const auto& material = materials_table[s.material[worst]];
  const std::string of = " of the Rayleigh step " + engineering(best, "s") + " of particle " +
                         std::to_string(s.id[worst]) + " (radius " + engineering(s.radius[worst], "m") +
                         ", material '" + material.name + "')";
  if (dt > params.max_time_step_fraction * best)
    throw config_error("granulartriax::simulation: time_step " + engineering(dt, "s") + " is " +
                       fraction_text(params.max_time_step_fraction) + of +
                       ", above max_time_step_fraction = " + significant(params.max_time_step_fraction, 3));
  if (!(dt > restitution_warning_fraction * best)) return;
  real error = 0;
  std::string pair_name;
  for (std::size_t a = 0; a < materials; ++a) {
    for (std::size_t b = a; b < materials; ++b) {
      if (smallest[a] == s.size() || smallest[b] == s.size()) continue;
      const auto ma = static_cast<material::material_id>(a), mb = static_cast<material::material_id>(b);
      const auto& pair = materials_table.constants(ma, mb);
      if (!materials_table.pair_is_set(ma, mb) || !(pair.restitution < 1)) continue;
      const std::size_t i = smallest[a], j = smallest[b];
      const real inverse = s.inv_mass[i] + s.inv_mass[j];  // 1/m* (0 for a fixed particle)
      const real ri = s.radius[i], rj = s.radius[j];
      if (!(inverse > 0)) continue;
      const real e = integrate::restitution_error(1 / inverse, ri * rj / (ri + rj), pair.effective_youngs,
                                                  pair.restitution, dt);
      if (e > error) {
        error = e;
        pair_name = "'" + materials_table[ma].name + "'-'" + materials_table[mb].name +
                    "' (input restitution " + significant(pair.restitution, 3) + ")";
      }
    }
  }
  if (pair_name.empty()) return;
  std::string text =
      "time_step " + engineering(dt, "s") + " is " + fraction_text(restitution_warning_fraction) + of +
      ", above " + significant(restitution_warning_fraction, 3) +
      " of it: the restitution is off there; a head-on impact of the smallest particles of the pair " +
      pair_name + " at 0.1-1 m/s rebounds up to " + significant(100 * error, 2) + " % off";
  if (std::find(warnings.begin(), warnings.end(), text) == warnings.end())
    warnings.push_back(std::move(text));
}

}  // namespace granulartriax::simulation
