// SPDX-License-Identifier: MIT
// The triaxial protocol's own fields in a checkpoint (docs/checkpoints.md): its progress through
// the stages, the record rows, the summary, the bonds, the membrane triangles by particle id, and
// the parameter text that resume() compares. The simulation's state is its own
// (simulation::save_state), the confinement policy's its own (save/load); the protocol's
// checkpoint_payload and resume() put them in order.
#pragma once

#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/recorder.hpp>
#include <granulartriax/triaxial/settle.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace granulartriax::triaxial {

/// Where consolidate() is: a checkpoint inside it resumes the right settle.
enum class consolidation : std::uint8_t { not_started, pour, platen };

/// The protocol's progress through its stages, which a checkpoint keeps.
struct protocol_progress {
  stage at = stage::consolidate;
  bool loop_started = false;  ///< the current stage's set-up is done and its loop is running
  consolidation phase = consolidation::not_started;
  settle_start settle_from;
  real confine_t0 = 0;             ///< start of the confinement ramp [s]
  real top0 = 0;                   ///< top platen at the start of shearing [m]
  real shear_height = 0;           ///< platen separation at the start of shearing [m]
  real shear_membrane_radius = 0;  ///< mean membrane radius at the start of shearing [m]
  std::size_t snapshot_next = 0;   ///< the next snapshot stroke, by index in sorted order
  bool warned = false;             ///< the inertial-number warning was given
  real membrane_radius0 = 0;       ///< the membrane's centres from the axis, as built [m]
  real membrane_pitch = 0;         ///< axial distance between membrane rings [m]
  real peak_overlap = 0;           ///< largest overlap ratio since the last record row [-]
  triaxial_summary summary;
  std::vector<record_row> rows;
  std::size_t balance_rows = 0;  ///< rows of membrane_balance.csv
};

/// A byte that must be 0 or 1.
[[nodiscard]] inline bool read_flag(binary_reader& r, const char* field) {
  const auto v = r.get<std::uint8_t>(field);
  if (v > 1) r.fail(field, "neither 0 nor 1");
  return v == 1;
}

/// The record rows field by field, in for_each_record_field's order (the struct has padding,
/// whose bytes are not state).
inline void write_record_rows(binary_writer& w, const std::vector<record_row>& rows) {
  w.put<std::uint64_t>(rows.size());
  for (const record_row& x : rows)
    for_each_record_field(x, [&w](const char*, const auto& v, int) {
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::size_t>)
        w.put<std::uint64_t>(v);
      else
        w.put(v);
    });
}
[[nodiscard]] inline std::vector<record_row> read_record_rows(binary_reader& r) {
  const auto n = r.get<std::uint64_t>("record rows");
  if (n > 100000000) r.fail("record rows", "implausibly many");
  std::vector<record_row> rows;
  for (std::uint64_t k = 0; k < n; ++k) {
    record_row x;
    for_each_record_field(x, [&r](const char*, auto& v, int) {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, std::size_t>)
        v = static_cast<std::size_t>(r.get<std::uint64_t>("record rows"));
      else
        v = r.get<T>("record rows");
      if constexpr (std::is_same_v<T, stage>)
        if (static_cast<int>(v) < 0 || v > stage::done) r.fail("record rows", "not a stage");
    });
    rows.push_back(x);
  }
  return rows;
}

/// The summary, field by field.
inline void write_summary(binary_writer& w, const triaxial_summary& m) {
  w.put<std::uint64_t>(m.grains);
  w.put<std::uint64_t>(m.membrane_particles);
  w.put<std::uint64_t>(m.bonds);
  for (real x : {m.time_step, m.initial_height, m.initial_radius, m.packing_fraction, m.bulk_packing_fraction,
                 m.consolidated_radial_stress, m.consolidated_axial_stress, m.mean_diameter,
                 m.max_inertial_number, m.peak_deviatoric_load, m.peak_overlap_ratio})
    w.put(x);
  for (const auto* list : {&m.warnings, &m.files}) {
    w.put<std::uint64_t>(list->size());
    for (const auto& t : *list) w.put_string(t);
  }
}
[[nodiscard]] inline triaxial_summary read_summary(binary_reader& r) {
  triaxial_summary m;
  m.grains = r.get<std::uint64_t>("summary");
  m.membrane_particles = r.get<std::uint64_t>("summary");
  m.bonds = r.get<std::uint64_t>("summary");
  for (real* x : {&m.time_step, &m.initial_height, &m.initial_radius, &m.packing_fraction,
                  &m.bulk_packing_fraction, &m.consolidated_radial_stress, &m.consolidated_axial_stress,
                  &m.mean_diameter, &m.max_inertial_number, &m.peak_deviatoric_load, &m.peak_overlap_ratio})
    *x = r.get<real>("summary");
  for (auto* list : {&m.warnings, &m.files}) {
    const auto n = r.get<std::uint64_t>("summary lists");
    if (n > 100000) r.fail("summary lists", "implausibly long");
    list->clear();
    for (std::uint64_t k = 0; k < n; ++k) list->push_back(r.get_string("summary lists"));
  }
  return m;
}

/// The progress, field by field.
inline void write_progress(binary_writer& w, const protocol_progress& s) {
  w.put(s.at);
  w.put<std::uint8_t>(s.loop_started ? 1 : 0);
  w.put(s.phase);
  w.put(s.settle_from);
  w.put(s.confine_t0);
  w.put(s.top0);
  w.put(s.shear_height);
  w.put(s.shear_membrane_radius);
  w.put<std::uint64_t>(s.snapshot_next);
  w.put<std::uint8_t>(s.warned ? 1 : 0);
  w.put(s.membrane_radius0);
  w.put(s.membrane_pitch);
  w.put(s.peak_overlap);
  write_summary(w, s.summary);
  write_record_rows(w, s.rows);
  w.put<std::uint64_t>(s.balance_rows);
}
[[nodiscard]] inline protocol_progress read_progress(binary_reader& r) {
  protocol_progress s;
  s.at = r.get<stage>("stage");
  if (static_cast<int>(s.at) < 0 || s.at > stage::done) r.fail("stage", "not a stage");
  s.loop_started = read_flag(r, "loop started");
  s.phase = r.get<consolidation>("consolidation phase");
  if (s.phase > consolidation::platen) r.fail("consolidation phase", "not a phase");
  s.settle_from = r.get<settle_start>("settle start");
  s.confine_t0 = r.get<real>("confinement start");
  s.top0 = r.get<real>("top platen at the start of shearing");
  s.shear_height = r.get<real>("height at the start of shearing");
  s.shear_membrane_radius = r.get<real>("membrane radius at the start of shearing");
  s.snapshot_next = static_cast<std::size_t>(r.get<std::uint64_t>("next snapshot"));
  s.warned = read_flag(r, "inertia warning");
  s.membrane_radius0 = r.get<real>("membrane radius");
  s.membrane_pitch = r.get<real>("membrane pitch");
  s.peak_overlap = r.get<real>("peak overlap since the last row");
  s.summary = read_summary(r);
  s.rows = read_record_rows(r);
  s.balance_rows = static_cast<std::size_t>(r.get<std::uint64_t>("balance rows"));
  return s;
}

/// The bonds by particle id, with their springs and the forces of the last step.
inline void write_bonds(binary_writer& w, const bond::bond_list& bonds) {
  w.tag("BOND");
  std::vector<particle_id> bond_i, bond_j;
  std::vector<real> bond_rest, bond_spring;
  for (const bond::bond_state& b : bonds.state()) {
    bond_i.push_back(b.id_i);
    bond_j.push_back(b.id_j);
    bond_rest.push_back(b.rest_length);
    bond_spring.insert(bond_spring.end(), {b.spring.x(), b.spring.y(), b.spring.z()});
  }
  w.put_array(bond_i);
  w.put_array(bond_j);
  w.put_array(bond_rest);
  w.put_array(bond_spring);
  std::vector<real> bond_force;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const vec3 f = bonds.force(b);
    bond_force.insert(bond_force.end(), {f.x(), f.y(), f.z()});
  }
  w.put_array(bond_force);
}
/// Restores what write_bonds() wrote into `bonds`, onto the restored store `s`.
template <class Store>
void read_bonds(binary_reader& r, const Store& s, bond::bond_list& bonds) {
  r.expect_tag("BOND");
  std::vector<particle_id> bond_i, bond_j;
  std::vector<real> bond_rest, bond_spring;
  r.get_array(bond_i, "bonds");
  r.get_array(bond_j, "bonds", bond_i.size());
  r.get_array(bond_rest, "bond rest lengths", bond_i.size());
  r.get_array(bond_spring, "bond springs", 3 * bond_i.size());
  std::vector<real> bond_force;
  r.get_array(bond_force, "bond forces", 3 * bond_i.size());
  std::vector<bond::bond_state> states(bond_i.size());
  for (std::size_t k = 0; k < states.size(); ++k)
    states[k] = {bond_i[k], bond_j[k], bond_rest[k],
                 vec3(bond_spring[3 * k], bond_spring[3 * k + 1], bond_spring[3 * k + 2])};
  try {
    bonds.restore(s, states);
  } catch (const config_error& e) {
    r.fail("bonds", e.what());
  }
  // The forces of the last step (the membrane's force balance reads them before the next).
  std::copy(bond_force.begin(), bond_force.end(), bonds.force_data());
}

/// The note stored in a checkpoint payload (what checkpoint_options::note held), read without
/// restoring anything: the tool rebuilds its parameters, and so its protocol, from it.
[[nodiscard]] inline std::string checkpoint_note(const std::string& payload, const std::string& source) {
  binary_reader r(payload, source);
  r.expect_tag("TRIX");
  (void)r.get<std::uint32_t>("triaxial layout");
  return r.get_string("note");
}

/// Membrane triangles by particle ids -> slots of the restored store.
template <class Store>
[[nodiscard]] std::vector<std::array<index_t, 3>> slots_of(const std::vector<std::array<particle_id, 3>>& ids,
                                                           const Store& s, const binary_reader& r) {
  std::unordered_map<particle_id, index_t> slot;
  for (std::size_t k = 0; k < s.size(); ++k) slot.emplace(s.id[k], static_cast<index_t>(k));
  std::vector<std::array<index_t, 3>> out;
  out.reserve(ids.size());
  for (const auto& t : ids) {
    std::array<index_t, 3> v{};
    for (int c = 0; c < 3; ++c) {
      const auto it = slot.find(t[c]);
      if (it == slot.end())
        r.fail("membrane triangles", "particle " + std::to_string(t[c]) + " is not in the store");
      v[c] = it->second;
    }
    out.push_back(v);
  }
  return out;
}

/// Every parameter that shapes the run, one `name = value` line each (%.17g), the confinement
/// policy by its parameter_code: a checkpoint keeps it, and resume() refuses parameters that
/// differ. Output folder and threads excluded.
template <bond::DescribedBondLaw Bond>
[[nodiscard]] std::string parameter_text(const basic_triaxial_params<Bond>& p, real time_step,
                                         int confinement_code) {
  std::string t;
  auto line = [&](const std::string& name, double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    t += name + " = " + b + "\n";
  };
  const auto& sp = p.specimen;
  for (std::size_t k = 0; k < sp.layers.size(); ++k) {
    const std::string l = "specimen.layers[" + std::to_string(k) + "].";
    line(l + "diameter", sp.layers[k].diameter);
    line(l + "diameter_max", sp.layers[k].diameter_max);
    line(l + "share", sp.layers[k].share);
  }
  line("specimen.basis", static_cast<int>(sp.basis));
  line("specimen.amount", sp.amount);
  line("specimen.packing_fraction", sp.packing_fraction);
  line("specimen.mould_radius", sp.mould_radius);
  line("specimen.centre_x", sp.centre_x);
  line("specimen.centre_y", sp.centre_y);
  line("specimen.z_bottom", sp.z_bottom);
  line("specimen.spacing", sp.spacing);
  line("specimen.jitter", sp.jitter);
  line("specimen.speed", sp.speed);
  line("specimen.seed", static_cast<double>(sp.seed));
  line("youngs_scale", p.youngs_scale);
  line("max_speed", p.max_speed);
  line("time_step", time_step);
  line("gravity", p.gravity);
  for (const auto& [name, c] : {std::pair{"pour", p.pour}, std::pair{"platen_settle", p.platen_settle}}) {
    line(std::string(name) + ".energy_ratio", c.energy_ratio);
    line(std::string(name) + ".min_time", c.min_time);
    line(std::string(name) + ".max_time", c.max_time);
    line(std::string(name) + ".check_every", static_cast<double>(c.check_every));
  }
  line("pour_friction_scale", p.pour_friction_scale);
  line("membrane_particle_radius", p.membrane_particle_radius);
  p.bond.for_each_parameter([&](const char* name, real v) { line(std::string("bond.") + name, v); });
  line("confinement", confinement_code);
  line("pressure", p.pressure);
  line("ramp_time", p.ramp_time);
  line("hold_time", p.hold_time);
  line("max_hold_time", p.max_hold_time);
  line("equilibrium_ratio", p.equilibrium_ratio);
  line("axial_tolerance", p.axial_tolerance);
  line("axial", static_cast<int>(p.axial));
  line("platen_max_speed", p.platen_max_speed);
  line("platen_servo_band", p.platen_servo_band);
  line("wall_servo_gain", p.wall_servo_gain);
  line("wall_max_speed", p.wall_max_speed);
  // Only when not the default: a checkpoint written before the option existed still matches.
  if (p.pressure_surface != confinement::pressure_surface::specimen)
    line("pressure_surface", static_cast<int>(p.pressure_surface));
  line("loading_rate", p.loading_rate);
  line("rate_scale", p.rate_scale);
  line("stroke", p.stroke);
  line("records_per_stage", static_cast<double>(p.records_per_stage));
  for (std::size_t k = 0; k < p.snapshot_strokes.size(); ++k)
    line("snapshot_strokes[" + std::to_string(k) + "]", p.snapshot_strokes[k]);
  t += "label = " + p.label + "\n";
  return t;
}

/// Throws config_error naming the first line of `now` that differs from `saved`.
inline void compare_parameters(const std::string& saved, const std::string& now, const std::string& source) {
  if (saved == now) return;
  std::istringstream a(saved), b(now);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) break;
    if (ga && gb && la == lb) continue;
    throw config_error(
        "granulartriax::triaxial: " + source + " was written with other parameters: checkpoint has '" +
        (ga ? la : std::string("(nothing)")) + "', this run '" + (gb ? lb : std::string("(nothing)")) + "'");
  }
}

}  // namespace granulartriax::triaxial
