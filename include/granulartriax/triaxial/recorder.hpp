// SPDX-License-Identifier: MIT
// The triaxial test's time series: one CSV row per record, flushed as it is written so that a run
// that stops (fault, signal) keeps every row it recorded.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <cstddef>
#include <cstdio>
#include <fstream>
#include <string>

namespace granulartriax::triaxial {

/// The stages of the protocol, in order.
enum class stage { consolidate, membrane, confine, shear, done };

[[nodiscard]] inline const char* stage_name(stage s) {
  switch (s) {
    case stage::consolidate: return "consolidate";
    case stage::membrane: return "membrane";
    case stage::confine: return "confine";
    case stage::shear: return "shear";
    case stage::done: return "done";
  }
  return "?";
}

/// One row of the record. SI units; strains and loads with the signs of soil mechanics:
/// compression positive.
struct record_row {
  real time = 0;                  ///< simulated time [s]
  stage at = stage::confine;
  std::size_t step = 0;
  real stroke = 0;                ///< downward travel of the top platen since shearing began [m]
  real axial_strain = 0;          ///< stroke / (platen separation at the start of shearing) [-]
  real top_force = 0;             ///< force of the specimen on the top platen, upwards [N]
  real bottom_force = 0;          ///< force of the specimen on the bottom platen, downwards [N]
  real deviatoric_load = 0;       ///< top_force - applied_pressure A [N] (A = pi r0^2, the specimen's cross-section)
  real deviatoric_stress = 0;     ///< q = deviatoric_load / A [Pa]
  real applied_pressure = 0;      ///< the confinement applied now (ramped) [Pa]
  real membrane_radius = 0;       ///< mean distance of the free membrane particles' centres from the axis [m]
  /// 1 - V/V0 with V = pi (membrane_radius - r_m)^2 h [-]; V0: at the start of shearing in the
  /// shear stage, the membrane as built in the confine stage
  real volumetric_strain = 0;
  real kinetic_energy = 0;        ///< of every free particle [J]
  real inertial_number = 0;       ///< I = (v/h) d_mean sqrt(rho / P) [-], 0 before shearing
  std::size_t contacts = 0;       ///< grain-grain contacts
  real coordination_number = 0;   ///< 2 contacts / grains [-]
  real unbalanced_force_ratio = 0;///< mean |net force| / mean |contact force| over the grains [-]
  real height = 0;                ///< platen separation h [m]
  /// The largest overlap of any contact (pairs and walls) over the smaller radius, in the steps
  /// since the previous row [-]: the margin to the simulation's max_overlap, where the run stops
  real peak_overlap_ratio = 0;
};

/// Writes record rows to a CSV file, one line each, flushed.
class recorder {
public:
  recorder() = default;
  /// Creates (truncates) `path` and writes the header; throws io_error when it cannot.
  explicit recorder(const std::string& path) : m_path(path), m_out(path, std::ios::trunc) {
    if (!m_out) throw io_error(path, 0, "", "cannot create the record file");
    m_out << "time,stage,step,stroke,axial_strain,top_force,bottom_force,deviatoric_load,deviatoric_stress,"
             "applied_pressure,membrane_radius,volumetric_strain,kinetic_energy,inertial_number,contacts,"
             "coordination_number,unbalanced_force_ratio,height,peak_overlap_ratio\n";
    m_out.flush();
    if (!m_out) throw io_error(path, 1, "", "writing the record header failed");
  }

  [[nodiscard]] bool is_open() const { return m_out.is_open(); }
  [[nodiscard]] const std::string& path() const { return m_path; }
  [[nodiscard]] std::size_t rows() const { return m_rows; }

  void write(const record_row& r) {
    if (!m_out.is_open()) return;
    char line[768];
    std::snprintf(line, sizeof line,
                  "%.9g,%s,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%zu,%.6g,%.6g,%.9g,%.6g\n", r.time,
                  stage_name(r.at), r.step, r.stroke, r.axial_strain, r.top_force, r.bottom_force,
                  r.deviatoric_load, r.deviatoric_stress, r.applied_pressure, r.membrane_radius,
                  r.volumetric_strain, r.kinetic_energy, r.inertial_number, r.contacts, r.coordination_number,
                  r.unbalanced_force_ratio, r.height, r.peak_overlap_ratio);
    m_out << line;
    m_out.flush();
    ++m_rows;
    if (!m_out) throw io_error(m_path, m_rows + 1, "", "writing a record row failed (disk full?)");
  }

private:
  std::string m_path;
  std::ofstream m_out;
  std::size_t m_rows = 0;
};

} // namespace granulartriax::triaxial
