// SPDX-License-Identifier: MIT
// The triaxial test's own fields in a checkpoint (docs/checkpoints.md): the record rows, the
// summary, the membrane triangles by particle id, and the parameter text that resume() compares.
// The simulation's state is its own (simulation::save_state); the protocol's progress is written
// by triaxial_test::checkpoint_payload, which calls these.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/recorder.hpp>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace granulartriax::triaxial {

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
  for (real x : {m.time_step, m.initial_height, m.initial_radius, m.packing_fraction, m.mean_diameter,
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
  for (real* x : {&m.time_step, &m.initial_height, &m.initial_radius, &m.packing_fraction, &m.mean_diameter,
                  &m.max_inertial_number, &m.peak_deviatoric_load, &m.peak_overlap_ratio})
    *x = r.get<real>("summary");
  for (auto* list : {&m.warnings, &m.files}) {
    const auto n = r.get<std::uint64_t>("summary lists");
    if (n > 100000) r.fail("summary lists", "implausibly long");
    list->clear();
    for (std::uint64_t k = 0; k < n; ++k) list->push_back(r.get_string("summary lists"));
  }
  return m;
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

/// Every parameter that shapes the run, one `name = value` line each (%.17g): a checkpoint
/// keeps it, and resume() refuses parameters that differ. Output folder and threads excluded.
[[nodiscard]] inline std::string parameter_text(const triaxial_params& p, real time_step) {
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
  line("membrane_particle_radius", p.membrane_particle_radius);
  line("bond.normal_stiffness", p.bond.normal_stiffness);
  line("bond.tangential_stiffness", p.bond.tangential_stiffness);
  line("bond.normal_damping", p.bond.normal_damping);
  line("bond.tangential_damping", p.bond.tangential_damping);
  line("confinement", static_cast<int>(p.confinement));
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

} // namespace granulartriax::triaxial
