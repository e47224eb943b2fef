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
#include <type_traits>

namespace granulartriax::triaxial {

/// The stages of the protocol, in order.
enum class stage { consolidate, membrane, confine, shear, done };

[[nodiscard]] inline const char* stage_name(stage s) {
  switch (s) {
  case stage::consolidate:
    return "consolidate";
  case stage::membrane:
    return "membrane";
  case stage::confine:
    return "confine";
  case stage::shear:
    return "shear";
  case stage::done:
    return "done";
  }
  return "?";
}

/// One row of the record. SI units; strains and loads with the signs of soil mechanics:
/// compression positive.
struct record_row {
  real time = 0;  ///< simulated time [s]
  stage at = stage::confine;
  std::size_t step = 0;
  real stroke = 0;        ///< downward travel of the top platen since shearing began [m]
  real axial_strain = 0;  ///< stroke / (platen separation at the start of shearing) [-]
  real top_force = 0;     ///< force of the specimen on the top platen, upwards [N]
  real bottom_force = 0;  ///< force of the specimen on the bottom platen, downwards [N]
  real deviatoric_load =
      0;  ///< top_force - applied_pressure A [N] (A = pi r0^2, the specimen's cross-section)
  real deviatoric_stress = 0;  ///< q = deviatoric_load / A [Pa]
  real applied_pressure = 0;   ///< the confinement applied now (ramped) [Pa]
  real membrane_radius = 0;    ///< mean distance of the free membrane particles' centres from the axis [m]
  /// 1 - V/V0 with V = pi (membrane_radius - r_m)^2 h [-]; V0: at the start of shearing in the
  /// shear stage, the membrane as built in the confine stage
  real volumetric_strain = 0;
  real kinetic_energy = 0;          ///< of every free particle [J]
  real inertial_number = 0;         ///< I = (v/h) d_mean sqrt(rho / P) [-], 0 before shearing
  std::size_t contacts = 0;         ///< grain-grain contacts
  real coordination_number = 0;     ///< 2 contacts / grains [-]
  real unbalanced_force_ratio = 0;  ///< mean |net force| / mean |contact force| over the grains [-]
  real height = 0;                  ///< platen separation h [m]
  /// The largest overlap of any contact (pairs and walls) over the smaller radius, in the steps
  /// since the previous row [-]: the margin to the simulation's max_overlap, where the run stops
  real peak_overlap_ratio = 0;
};

/// The record's fields in the order of record.csv's columns, each with the significant digits
/// it is written with (0: not a real): `f(name, field, digits)` for each. The one list that the
/// recorder's header and rows and the checkpoint's (write_record_rows, checkpoint_fields.hpp) follow;
/// `Row` is record_row or const record_row.
template <class Row, class F>
void for_each_record_field(Row& r, F&& f) {
  f("time", r.time, 9);
  f("stage", r.at, 0);
  f("step", r.step, 0);
  f("stroke", r.stroke, 9);
  f("axial_strain", r.axial_strain, 9);
  f("top_force", r.top_force, 9);
  f("bottom_force", r.bottom_force, 9);
  f("deviatoric_load", r.deviatoric_load, 9);
  f("deviatoric_stress", r.deviatoric_stress, 9);
  f("applied_pressure", r.applied_pressure, 9);
  f("membrane_radius", r.membrane_radius, 9);
  f("volumetric_strain", r.volumetric_strain, 9);
  f("kinetic_energy", r.kinetic_energy, 9);
  f("inertial_number", r.inertial_number, 9);
  f("contacts", r.contacts, 0);
  f("coordination_number", r.coordination_number, 6);
  f("unbalanced_force_ratio", r.unbalanced_force_ratio, 6);
  f("height", r.height, 9);
  f("peak_overlap_ratio", r.peak_overlap_ratio, 6);
}

/// The header line of record.csv, without its newline.
[[nodiscard]] inline std::string record_header() {
  std::string h;
  const record_row r;
  for_each_record_field(
      r, [&h](const char* name, const auto&, int) { h += (h.empty() ? "" : ",") + std::string(name); });
  return h;
}

/// One line of record.csv, without its newline.
[[nodiscard]] inline std::string record_line(const record_row& r) {
  std::string line;
  for_each_record_field(r, [&line](const char*, const auto& v, int digits) {
    using T = std::decay_t<decltype(v)>;
    char b[64];
    if constexpr (std::is_same_v<T, stage>)
      std::snprintf(b, sizeof b, "%s", stage_name(v));
    else if constexpr (std::is_same_v<T, std::size_t>)
      std::snprintf(b, sizeof b, "%zu", v);
    else
      std::snprintf(b, sizeof b, "%.*g", digits, static_cast<double>(v));
    line += (line.empty() ? "" : ",") + std::string(b);
  });
  return line;
}

/// Writes record rows to a CSV file, one line each, flushed.
class recorder {
public:
  recorder() = default;
  /// Creates (truncates) `path` and writes the header; throws io_error when it cannot.
  explicit recorder(const std::string& path) : m_path(path), m_out(path, std::ios::trunc) {
    if (!m_out) throw io_error(path, 0, "", "cannot create the record file");
    m_out << record_header() << '\n';
    m_out.flush();
    if (!m_out) throw io_error(path, 1, "", "writing the record header failed");
  }

  [[nodiscard]] bool is_open() const { return m_out.is_open(); }
  [[nodiscard]] const std::string& path() const { return m_path; }
  [[nodiscard]] std::size_t rows() const { return m_rows; }

  void write(const record_row& r) {
    if (!m_out.is_open()) return;
    m_out << record_line(r) << '\n';
    m_out.flush();
    ++m_rows;
    if (!m_out) throw io_error(m_path, m_rows + 1, "", "writing a record row failed (disk full?)");
  }

private:
  std::string m_path;
  std::ofstream m_out;
  std::size_t m_rows = 0;
};

}  // namespace granulartriax::triaxial
