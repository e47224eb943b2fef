// SPDX-License-Identifier: MIT
// Named material presets: the paper's Table 1 (glass beads, latex membrane, loading plate).
#pragma once

#include <granulartriax/material/material_table.hpp>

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
inline paper_materials paper_table_1() {
  paper_materials p;
  p.glass = p.table.add({"glass", 70e9, 0.22, 2500});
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

} // namespace granulartriax::material
