// SPDX-License-Identifier: MIT
// The pieces of the triaxial protocol's consolidation: a consolidated snapshot's grains checked
// against the mould, the mould and the platens as walls, the pour's friction, and the specimen's
// snapshot (its packing fraction: packing.hpp).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>
#include <granulartriax/triaxial/packing.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/specimen.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// How far a consolidated grain may reach past the mould or the floor, over its radius: its
/// overlap with the wall it rests on.
inline constexpr real consolidated_wall_tolerance = 0.1;

/// The grains of a consolidated snapshot `s` (named `source` in messages), at rest, of material
/// `glass`. Throws config_error when it is empty or a grain lies outside the mould of `sp` by more than
/// consolidated_wall_tolerance of its radius.
[[nodiscard]] inline std::vector<storage::particle_init> consolidated_grains(const io::snapshot& s,
                                                                             const specimen_params& sp,
                                                                             material::material_id glass,
                                                                             const std::string& source) {
  if (s.size() == 0) throw config_error("granulartriax::triaxial: " + source + " holds no particle");
  std::vector<storage::particle_init> out;
  out.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    storage::particle_init q;
    q.id = s.id[k];
    q.position = s.position[k];
    q.radius = s.radius[k];
    q.species = s.species[k];
    q.material = glass;
    q.groups = storage::group_glass;
    // Grains at rest press into the mould and the floor: their Hertz overlaps under the weight
    // of 80 mm of glass reach 1.5e-3 of the radius (5 mm beads, a paper-size pour). A tenth of a
    // radius still refuses a file of another mould (whose walls stand millimetres apart).
    const real rho = std::hypot(q.position.x() - sp.centre_x, q.position.y() - sp.centre_y);
    if (rho + q.radius > sp.mould_radius + consolidated_wall_tolerance * q.radius ||
        q.position.z() - q.radius < sp.z_bottom - consolidated_wall_tolerance * q.radius)
      throw config_error("granulartriax::triaxial: " + source + ": particle " + std::to_string(q.id) +
                         " lies outside the mould (radius " + std::to_string(sp.mould_radius) + " m, floor " +
                         std::to_string(sp.z_bottom) + " m)");
    out.push_back(q);
  }
  return out;
}

/// Adds the bottom platen (the simulation's first plane) and the mould around the specimen of
/// `sp`, both of material `plate`.
template <class Sim>
void add_mould_and_floor(Sim& sim, const specimen_params& sp, material::material_id plate) {
  sim.add_plane({.name = "bottom_platen",
                 .point = vec3(sp.centre_x, sp.centre_y, sp.z_bottom),
                 .normal = vec3::UnitZ(),
                 .material = plate});
  sim.add_cylinder({.name = "mould",
                    .centre_x = sp.centre_x,
                    .centre_y = sp.centre_y,
                    .radius = sp.mould_radius,
                    .material = plate});
}

/// Adds the top platen (the simulation's second plane) on the highest grain.
template <class Sim>
void lay_top_platen(Sim& sim, const specimen_params& sp, material::material_id plate) {
  const auto& s = sim.particles();
  real top = sp.z_bottom;
  for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.position.z[i] + s.radius[i]);
  sim.add_plane({.name = "top_platen",
                 .point = vec3(sp.centre_x, sp.centre_y, top),
                 .normal = -vec3::UnitZ(),
                 .material = plate});
}

/// Sets the sliding and rolling friction of every pair of material `grain` in `sim` (with the
/// grains and with the walls' materials) to `scale` times its value in `table` (Table 1), the
/// restitution unchanged: the pour's densification (pour_friction_scale), and with scale 1 Table 1
/// again.
template <class Sim>
void scale_grain_friction(Sim& sim, const material::material_table& table, material::material_id grain,
                          real scale) {
  for (std::size_t b = 0; b < table.size(); ++b) {
    const auto other = static_cast<material::material_id>(b);
    if (!table.pair_is_set(grain, other)) continue;
    material::pair_properties p = table.pair(grain, other);
    p.static_friction *= scale;
    p.rolling_friction *= scale;
    sim.set_pair_properties(grain, other, p);
  }
}

/// The consolidated specimen of `sp` in `sim` under the top platen at `top` [m] into `m`: its
/// height h0, its packing fractions, overall (grain volume over pi R^2 h0) and in the bulk (the
/// cylinder 2 mean diameters inside the mould and the platens; m.mean_diameter set before), and the
/// stresses on the mould's wall (its radial load over 2 pi R h0) and on the bottom platen (its
/// axial load over pi R^2), from the walls' loads of the last step. The mould is the simulation's
/// only cylinder and the bottom platen its first plane (add_mould_and_floor()).
template <class Sim>
void measure_consolidated(triaxial_summary& m, const Sim& sim, const specimen_params& sp, real top) {
  const storage::particle_store& s = sim.particles();
  const geometry::wall_load& mould = sim.cylinder_load(0);
  const geometry::wall_load& bottom = sim.plane_load(0);
  m.initial_height = top - sp.z_bottom;
  const real R = sp.mould_radius;
  m.consolidated_radial_stress = mould.normal_force / (2 * std::numbers::pi_v<real> * R * m.initial_height);
  m.consolidated_axial_stress = std::abs(bottom.force.z()) / (std::numbers::pi_v<real> * R * R);
  m.packing_fraction = packing_fraction_in(s, sp.mould_radius, m.initial_height);
  m.bulk_packing_fraction = bulk_packing_fraction(s, sp.centre_x, sp.centre_y, sp.mould_radius, sp.z_bottom,
                                                  top, 2 * m.mean_diameter);
}

/// Writes the consolidated specimen `s` to the snapshot CSV `path`, the platens at sp.z_bottom and
/// `top` [m] and the mould radius in its comment, `label` right after "consolidated specimen" (the
/// protocol's label_suffix(): " (name)" or empty), and returns `path`.
inline std::string write_consolidated(const std::string& path, const storage::particle_store& s,
                                      const specimen_params& sp, real top, const std::string& label) {
  io::write_snapshot_csv(path, io::snapshot_of(s),
                         "consolidated specimen" + label + ": platens at z = " + std::to_string(sp.z_bottom) +
                             " and " + std::to_string(top) + " m, mould radius " +
                             std::to_string(sp.mould_radius) + " m");
  return path;
}

/// Mean diameter of the particles of `s` [m].
[[nodiscard]] inline real mean_diameter(const storage::particle_store& s) {
  real d = 0;
  for (std::size_t i = 0; i < s.size(); ++i) d += 2 * s.radius[i];
  return d / static_cast<real>(s.size());
}

}  // namespace granulartriax::triaxial
