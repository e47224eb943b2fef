// SPDX-License-Identifier: MIT
// The triaxial protocol's files at a snapshot stroke: particles (CSV and VTU), membrane contacts,
// and a row of membrane_balance.csv.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/io/vtu.hpp>
#include <granulartriax/triaxial/measurements.hpp>
#include <granulartriax/triaxial/parameters.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// Writes particles_stroke_XX.XXmm.csv and .vtu and membrane_contacts_stroke_XX.XXmm.csv into
/// `dir` for the snapshot at `stroke` [m]; `label_suffix` names the specimen in the comments.
/// Returns the paths written.
template <class Sim>
std::vector<std::string> write_snapshot_files(const std::string& dir, const std::string& label_suffix,
                                              const Sim& sim, real stroke) {
  char stem[64];
  std::snprintf(stem, sizeof stem, "stroke_%05.2fmm", 1e3 * stroke);
  const io::snapshot snap = io::snapshot_of(sim.particles());
  const std::string comment = "triaxial test" + label_suffix + " at stroke " + std::to_string(1e3 * stroke) +
                              " mm, t = " + std::to_string(sim.time()) + " s; membrane species " +
                              std::to_string(membrane_species);
  auto file = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  const std::string csv = file(std::string("particles_") + stem + ".csv");
  const std::string vtu = file(std::string("particles_") + stem + ".vtu");
  const std::string contacts = file(std::string("membrane_contacts_") + stem + ".csv");
  io::write_snapshot_csv(csv, snap, comment);
  io::write_particles_vtu(vtu, snap);
  io::write_contact_csv(contacts, membrane_contacts(sim),
                        comment + "; id_i = membrane particle, force on it");
  return {csv, vtu, contacts};
}

/// Appends one row of membrane_balance.csv at `path` (`first`: a new file, with its header).
/// Throws io_error when the write fails.
inline void append_balance_row(const std::string& path, bool first, const std::string& label_suffix,
                               real stroke, real time, const membrane_balance& b) {
  std::string row;
  if (first)
    row = "# triaxial test" + label_suffix +
          ": radial force balance of the free membrane particles at each snapshot [N] (docs/pressure.md)\n"
          "stroke_mm,time,contact_outward,confinement_inward,bond_inward,self_contact_inward,residual,"
          "ring_contact_outward,free_particles,ring_particles\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%zu\n", 1e3 * stroke,
                time, b.contact_outward, b.confinement_inward, b.bond_inward, b.self_contact_inward,
                b.residual(), b.ring_contact_outward, b.free_particles, b.ring_particles);
  row += buf;
  std::ofstream out(path, first ? std::ios::trunc : std::ios::app);
  out << row;
  out.close();
  if (!out) throw io_error(path, 0, "", "write failed (disk full?)");
}

}  // namespace granulartriax::triaxial
