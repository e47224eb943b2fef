// SPDX-License-Identifier: MIT
// Named material presets: the paper's Table 1 (glass beads, latex membrane, loading plate).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/material/material_table.hpp>

#include <string>

namespace granulartriax::material {

/// Ids of the three materials of the paper's Table 1 inside the table made by paper_table_1().
struct paper_materials {
  material_table table;
  material_id glass;
  material_id membrane;
  material_id loading_plate;
};

/// The paper's Table 1 (triaxial-segregated-dem.tex, Table "Simulation parameters"):
/// glass E 70 GPa, nu 0.22, rho 2500 kg/m^3; membrane E 0.25 GPa, nu 0.25, rho 1100 kg/m^3;
/// loading plate E 0.25 GPa, nu 0.25 (the table gives no density; walls need none).
/// Pairs glass-glass e 0.7, mu_s 0.5, mu_r 0.01; glass-membrane and glass-plate e 0.5, mu_s 0.1,
/// mu_r 0.01. The table leaves membrane-membrane and membrane-plate open: we take the
/// glass-membrane values for both (membrane particles barely touch either; bonds hold them).
/// `glass_youngs_scale` multiplies the glass's Young's modulus (the usual softening of DEM users,
/// which allows a time step 1/sqrt(scale) times larger for the beads); 1 is the paper. The
/// membrane and the plate keep theirs: the membrane's Hertz contact with the beads carries the
/// confinement, and softened it would let the membrane particles sink between the beads.
/// Throws config_error when the scale is not positive.
inline paper_materials paper_table_1(real glass_youngs_scale = 1) {
  if (!(glass_youngs_scale > 0) || !(glass_youngs_scale < 1e30))
    throw config_error("granulartriax::material::paper_table_1: glass_youngs_scale must be positive, got " +
                       std::to_string(glass_youngs_scale));
  paper_materials p;
  p.glass = p.table.add({"glass", 70e9 * glass_youngs_scale, 0.22, 2500});
  p.membrane = p.table.add({"membrane", 0.25e9, 0.25, 1100});
  // The plate is a wall; its density is never used, 2500 (a glass-like plate) keeps it valid.
  p.loading_plate = p.table.add({"loading_plate", 0.25e9, 0.25, 2500});
  p.table.set_pair(p.glass, p.glass, {0.7, 0.5, 0.01});
  p.table.set_pair(p.glass, p.membrane, {0.5, 0.1, 0.01});
  p.table.set_pair(p.glass, p.loading_plate, {0.5, 0.1, 0.01});
  p.table.set_pair(p.membrane, p.membrane, {0.5, 0.1, 0.01});
  p.table.set_pair(p.membrane, p.loading_plate, {0.5, 0.1, 0.01});
  p.table.set_pair(p.loading_plate, p.loading_plate, {0.5, 0.1, 0.01});
  return p;
}

}  // namespace granulartriax::material
