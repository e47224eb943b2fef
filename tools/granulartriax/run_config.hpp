// SPDX-License-Identifier: MIT
// The config file of `granulartriax run`: every key, its default (from the paper), its unit and
// its check, and the presets of the paper's five specimens in two sizes (the TOML reader:
// config_reader.hpp).
#pragma once

#include "tool_support.hpp"

#include "protocols.hpp"

#include <granulartriax/triaxial/parameters.hpp>

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace granulartriax::tool {

/// What a config file describes: the test and where its files go.
struct run_config {
  triaxial::triaxial_params test;
  std::string confinement = "radial_body_force";  ///< confine.model: which protocol runs (protocols.hpp)
  std::string consolidated;  ///< a consolidated.csv to start from instead of pouring ("" = pour)
  /// Where each key a config file or --set gave was set, "FILE:LINE" (the last one given): the
  /// checks across keys that the protocol makes name these (config_reader.hpp, locate_keys()).
  std::map<std::string, std::string> origin;
};

/// One key of the config file.
struct config_key {
  std::string name;  ///< "section.key"
  std::string unit;
  std::string help;
  std::function<std::string(const run_config&)> show;
  /// Sets the value from the node; returns an error message ("" when fine).
  std::function<std::string(run_config&, const toml::node&)> set;
};

/// The bounds of the string keys [bytes]: a label names files and begins every message line of
/// its test; a path as long as Linux takes (PATH_MAX).
inline constexpr std::size_t max_label_bytes = 200, max_path_bytes = 4096;

/// The most threads `threads` may ask for. OpenMP starts every thread asked for, each with its
/// stack: 100,000 crashed libgomp. A step does not get faster beyond the cores (docs/scaling.md),
/// so the bound is a margin over any machine the tool runs on, not a tuning.
inline constexpr long long max_threads = 1024;

/// The most snapshot strokes: each writes a snapshot, a VTU and the membrane's contacts (megabytes
/// at the paper's size); 200 is one every 0.05 mm of a 10 mm stroke.
inline constexpr std::size_t max_snapshots = 200;

/// The most record rows per stage: each is a line of record.csv and a check of the run.
inline constexpr long long max_records_per_stage = 1000000;

namespace detail {

/// The shortest %g text that reads back as exactly `v`, so that what --help and run_summary.toml
/// show is the value the test used.
inline std::string show_real(real v) {
  for (int digits = 6; digits < 17; ++digits) {
    std::string s = format("%.*g", digits, v);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return format("%.17g", v);
}

/// `s` as a TOML basic string: quoted, with quotes, backslashes and control characters escaped.
inline std::string toml_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\')
      out += std::string("\\") + ch;
    else if (u < 0x20 || u == 0x7f)
      out += format("\\u%04x", u);
    else
      out += ch;
  }
  return out + "\"";
}

enum class check { any, positive, non_negative, fraction, unit_interval };

inline const char* type_name(const toml::node& n) {
  switch (n.type()) {
  case toml::node_type::table:
    return "a table";
  case toml::node_type::array:
    return "an array";
  case toml::node_type::string:
    return "a string";
  case toml::node_type::integer:
    return "an integer";
  case toml::node_type::floating_point:
    return "a number";
  case toml::node_type::boolean:
    return "a boolean";
  case toml::node_type::date:
    return "a date";
  case toml::node_type::time:
    return "a time";
  case toml::node_type::date_time:
    return "a date-time";
  default:
    return "nothing";
  }
}

inline std::string real_from(const toml::node& n, real& out, check c) {
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) {
    if (c == check::positive && !(*v > 0)) return "must be positive, got " + show_real(*v);
    if (c == check::non_negative && !(*v >= 0)) return "must be >= 0, got " + show_real(*v);
    if (c == check::fraction && !(*v > 0 && *v < 1)) return "must lie in (0, 1), got " + show_real(*v);
    if (c == check::unit_interval && !(*v >= 0 && *v <= 1)) return "must lie in [0, 1], got " + show_real(*v);
    if (!std::isfinite(*v)) return "must be finite";
    out = *v;
    return "";
  }
  return std::string("must be a number, got ") + type_name(n);
}

template <class Get>
config_key real_key(std::string name, std::string unit, std::string help, Get get,
                    check c = check::positive) {
  return {std::move(name), std::move(unit), std::move(help),
          [get](const run_config& r) { return show_real(get(const_cast<run_config&>(r))); },
          [get, c](run_config& r, const toml::node& n) { return real_from(n, get(r), c); }};
}

/// An integer key in [min, max], checked as the file's 64-bit integer before it is narrowed to
/// the field's type (3000000000 must not become a negative thread count).
template <class Get>
config_key count_key(std::string name, std::string help, Get get, long long min, long long max) {
  return {std::move(name), "", std::move(help),
          [get](const run_config& r) { return std::to_string(get(const_cast<run_config&>(r))); },
          [get, min, max](run_config& r, const toml::node& n) -> std::string {
            auto v = n.value<long long>();
            if (!n.is_integer() || !v) return "must be an integer";
            if (*v < min) return "must be >= " + std::to_string(min) + ", got " + std::to_string(*v);
            if (*v > max) return "must be <= " + std::to_string(max) + ", got " + std::to_string(*v);
            using field = std::remove_reference_t<decltype(get(r))>;
            static_assert(std::is_integral_v<field>);
            get(r) = static_cast<field>(*v);  // in range: min and max fit the field (count_key's callers)
            return "";
          }};
}

template <class E>
config_key enum_key(std::string name, std::string help, std::function<E&(run_config&)> get,
                    std::vector<std::pair<std::string, E>> choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c.first;
  return {std::move(name), "", help + " (" + list + ")",
          [get, choices](const run_config& r) {
            for (const auto& c : choices)
              if (c.second == get(const_cast<run_config&>(r))) return "\"" + c.first + "\"";
            return std::string("?");
          },
          [get, choices, list](run_config& r, const toml::node& n) -> std::string {
            auto v = n.value<std::string>();
            if (!n.is_string() || !v) return "must be a string, one of " + list;
            for (const auto& c : choices)
              if (c.first == *v) {
                get(r) = c.second;
                return "";
              }
            return "must be one of " + list + ", got \"" + printable_excerpt(*v) + "\"";
          }};
}

/// A string key of at most `max_bytes` bytes without control characters (a line break or a NUL
/// in a label or a path would break the lines of messages, the record and run_summary.toml).
inline config_key string_key(std::string name, std::string help, std::function<std::string&(run_config&)> get,
                             std::size_t max_bytes) {
  return {std::move(name), "", std::move(help),
          [get](const run_config& r) { return toml_quoted(get(const_cast<run_config&>(r))); },
          [get, max_bytes](run_config& r, const toml::node& n) -> std::string {
            auto v = n.value<std::string>();
            if (!n.is_string() || !v) return "must be a string";
            if (v->size() > max_bytes)
              return "must be at most " + std::to_string(max_bytes) + " bytes, got " +
                     std::to_string(v->size()) + " ('" + printable_excerpt(*v) + "')";
            for (const char ch : *v)
              if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
                return "must not hold control characters, got '" + printable_excerpt(*v) + "'";
            get(r) = *v;
            return "";
          }};
}

}  // namespace detail

/// Every key of the config file, in the order --help lists them.
inline const std::vector<config_key>& config_keys() {
  using namespace detail;
  using triaxial::amount_basis;
  static const std::vector<config_key> keys = [] {
    std::vector<config_key> k;
    k.push_back(string_key(
        "label", "name of the specimen in messages and files",
        [](run_config& r) -> std::string& { return r.test.label; }, max_label_bytes));
    k.push_back(string_key(
        "output", "folder for the record, snapshots and consolidated.csv",
        [](run_config& r) -> std::string& { return r.test.output_dir; }, max_path_bytes));
    k.push_back(count_key(
        "threads", "OpenMP threads (0: automatic)", [](run_config& r) -> int& { return r.test.threads; }, 0,
        max_threads));
    k.push_back(enum_key<amount_basis>(
        "specimen.basis", "what amount measures",
        [](run_config& r) -> amount_basis& { return r.test.specimen.basis; },
        {{"height", amount_basis::height}, {"mass", amount_basis::mass}, {"count", amount_basis::count}}));
    k.push_back(real_key("specimen.amount", "m | kg | -", "settled height, total mass or particle count",
                         [](run_config& r) -> real& { return r.test.specimen.amount; }));
    k.push_back(real_key("specimen.packing_fraction", "-", "assumed to turn a height into a count",
                         [](run_config& r) -> real& { return r.test.specimen.packing_fraction; }));
    k.push_back(real_key("specimen.mould_radius", "m", "inner radius of the mould (the specimen's radius)",
                         [](run_config& r) -> real& { return r.test.specimen.mould_radius; }));
    k.push_back(count_key(
        "specimen.seed", "random seed of the insertion",
        [](run_config& r) -> std::uint64_t& { return r.test.specimen.seed; }, 0,
        std::numeric_limits<long long>::max()));
    k.push_back(string_key(
        "specimen.consolidated", "consolidated.csv of an earlier run to start from (skips the pour)",
        [](run_config& r) -> std::string& { return r.consolidated; }, max_path_bytes));
    k.push_back(real_key("material.glass_youngs_scale", "-", "multiplies the glass's E = 70 GPa (softening)",
                         [](run_config& r) -> real& { return r.test.youngs_scale; }));
    k.push_back(real_key(
        "time.time_step", "s", "0: time_step_fraction of the smallest Rayleigh step",
        [](run_config& r) -> real& { return r.test.time_step; }, check::non_negative));
    k.push_back(real_key("time.time_step_fraction", "-", "of the smallest Rayleigh step",
                         [](run_config& r) -> real& { return r.test.time_step_fraction; }));
    k.push_back(real_key(
        "time.gravity", "m/s^2", "along -z", [](run_config& r) -> real& { return r.test.gravity; },
        check::non_negative));
    k.push_back(real_key("consolidate.energy_ratio", "-", "settled: kinetic energy < ratio x sum(m) g d_mean",
                         [](run_config& r) -> real& { return r.test.pour.energy_ratio; }));
    k.push_back(real_key(
        "consolidate.min_time", "s", "pour at least this long",
        [](run_config& r) -> real& { return r.test.pour.min_time; }, check::non_negative));
    k.push_back(real_key("consolidate.max_time", "s", "error when not settled by then",
                         [](run_config& r) -> real& { return r.test.pour.max_time; }));
    k.push_back(real_key(
        "consolidate.pour_friction_scale", "-",
        "multiplies the grains' friction in the pour (densification; 0: frictionless); "
        "Table 1 is restored before the top platen is laid",
        [](run_config& r) -> real& { return r.test.pour_friction_scale; }, check::unit_interval));
    k.push_back(real_key("membrane.particle_radius", "m", "r_m, at most a third of the smallest bead radius",
                         [](run_config& r) -> real& { return r.test.membrane_particle_radius; }));
    k.push_back(real_key("membrane.normal_stiffness", "N/m", "bond k_n",
                         [](run_config& r) -> real& { return r.test.bond.normal_stiffness; }));
    k.push_back(real_key(
        "membrane.tangential_stiffness", "N/m", "bond k_t",
        [](run_config& r) -> real& { return r.test.bond.tangential_stiffness; }, check::non_negative));
    k.push_back(real_key(
        "membrane.normal_damping", "N s/m", "bond damping",
        [](run_config& r) -> real& { return r.test.bond.normal_damping; }, check::non_negative));
    k.push_back(real_key(
        "membrane.tangential_damping", "N s/m", "bond damping",
        [](run_config& r) -> real& { return r.test.bond.tangential_damping; }, check::non_negative));
    k.push_back(enum_key<std::string>(
        "confine.model", "confinement policy", [](run_config& r) -> std::string& { return r.confinement; },
        [] {
          std::vector<std::pair<std::string, std::string>> choices;
          for (const auto& name : confinement_names()) choices.emplace_back(name, name);
          return choices;
        }()));
    k.push_back(real_key("confine.pressure", "Pa", "confining pressure P",
                         [](run_config& r) -> real& { return r.test.pressure; }));
    k.push_back(enum_key<confinement::pressure_surface>(
        "confine.surface",
        "the cylinder P acts on: the specimen's surface, or (eq. 6 literally) the membrane's centres",
        [](run_config& r) -> confinement::pressure_surface& { return r.test.pressure_surface; },
        {{"specimen", confinement::pressure_surface::specimen},
         {"centres", confinement::pressure_surface::centres}}));
    k.push_back(real_key("confine.ramp_time", "s", "P grows linearly over this time",
                         [](run_config& r) -> real& { return r.test.ramp_time; }));
    k.push_back(real_key(
        "confine.hold_time", "s", "at least this long at full P before shearing",
        [](run_config& r) -> real& { return r.test.hold_time; }, check::non_negative));
    k.push_back(real_key("confine.max_hold_time", "s", "error when not in equilibrium by then",
                         [](run_config& r) -> real& { return r.test.max_hold_time; }));
    k.push_back(real_key("confine.equilibrium_ratio", "-", "unbalanced-force ratio of equilibrium",
                         [](run_config& r) -> real& { return r.test.equilibrium_ratio; }));
    k.push_back(enum_key<triaxial::axial_control>(
        "confine.axial", "top platen during the ramp",
        [](run_config& r) -> triaxial::axial_control& { return r.test.axial; },
        {{"isotropic", triaxial::axial_control::isotropic}, {"fixed", triaxial::axial_control::fixed}}));
    k.push_back(real_key("confine.axial_tolerance", "-", "isotropic: |sigma_a - P| / P at the end",
                         [](run_config& r) -> real& { return r.test.axial_tolerance; }));
    k.push_back(real_key("confine.platen_max_speed", "m/s", "the axial servo's speed limit",
                         [](run_config& r) -> real& { return r.test.platen_max_speed; }));
    k.push_back(real_key("confine.platen_servo_band", "-", "servo at full speed at this error / (P A)",
                         [](run_config& r) -> real& { return r.test.platen_servo_band; }));
    k.push_back(real_key("confine.wall_servo_gain", "m/(s Pa)",
                         "servo_cylinder: wall speed per pascal of error",
                         [](run_config& r) -> real& { return r.test.wall_servo_gain; }));
    k.push_back(real_key("confine.wall_max_speed", "m/s", "servo_cylinder: the wall's speed limit",
                         [](run_config& r) -> real& { return r.test.wall_max_speed; }));
    k.push_back(real_key("shear.loading_rate", "m/s", "top platen speed (paper: 5 mm/min)",
                         [](run_config& r) -> real& { return r.test.loading_rate; }));
    k.push_back(real_key("shear.rate_scale", "-", "multiplies loading_rate",
                         [](run_config& r) -> real& { return r.test.rate_scale; }));
    k.push_back(real_key("shear.stroke", "m", "total travel of the top platen",
                         [](run_config& r) -> real& { return r.test.stroke; }));
    k.push_back(count_key(
        "shear.records", "record rows over confine and over shear, each",
        [](run_config& r) -> std::size_t& { return r.test.records_per_stage; }, 1, max_records_per_stage));
    k.push_back({"shear.snapshot_strokes", "m", "strokes with a particle snapshot, VTU and membrane contacts",
                 [](const run_config& r) {
                   std::string s = "[";
                   for (real v : r.test.snapshot_strokes) s += (s.size() > 1 ? ", " : "") + show_real(v);
                   return s + "]";
                 },
                 [](run_config& r, const toml::node& n) -> std::string {
                   const toml::array* a = n.as_array();
                   if (!a) return "must be an array of numbers";
                   if (a->size() > max_snapshots)
                     return "must have at most " + std::to_string(max_snapshots) + " entries, got " +
                            std::to_string(a->size());
                   std::vector<real> v;
                   for (const auto& e : *a) {
                     real x = 0;
                     if (std::string m = real_from(e, x, check::non_negative); !m.empty())
                       return "entries " + m;
                     if (std::find(v.begin(), v.end(), x) != v.end())
                       return "entries must differ, " + show_real(x) + " appears twice";
                     v.push_back(x);
                   }
                   r.test.snapshot_strokes = v;
                   return "";
                 }});
    k.push_back(real_key(
        "checks.max_overlap", "-", "stop when two particles overlap by more than this x the smaller radius",
        [](run_config& r) -> real& { return r.test.max_overlap; }, check::fraction));
    return k;
  }();
  return keys;
}

/// Names of the five specimens of the paper (§2), coarse layer at the bottom of the segregated ones.
inline const std::vector<std::string>& paper_specimens() {
  static const std::vector<std::string> names{"mono3", "mono5", "seg4-3", "seg4.5-3", "seg5-3"};
  return names;
}

/// The preset of one of the paper's specimens in size "paper" (its dimensions and packing, Table 1, at 500
/// times 5 mm/min after a 0.2 s ramp: docs/convergence.md) or "quick" (half the diameter and height, glass
/// 100x softer, 240x the rate: a smoke test of minutes).
/// Throws usage_error on an unknown name.
inline run_config preset(const std::string& specimen, const std::string& size) {
  run_config c;
  auto& t = c.test;
  using L = triaxial::specimen_layer;
  if (specimen == "mono3")
    t.specimen.layers = {L{.diameter = 3e-3}};
  else if (specimen == "mono5")
    t.specimen.layers = {L{.diameter = 5e-3}};
  else if (specimen == "seg4-3")
    t.specimen.layers = {L{.diameter = 4e-3, .share = 0.5}, L{.diameter = 3e-3, .share = 0.5}};
  else if (specimen == "seg4.5-3")
    t.specimen.layers = {L{.diameter = 4.5e-3, .share = 0.5}, L{.diameter = 3e-3, .share = 0.5}};
  else if (specimen == "seg5-3")
    t.specimen.layers = {L{.diameter = 5e-3, .share = 0.5}, L{.diameter = 3e-3, .share = 0.5}};
  else
    throw usage_error("unknown specimen '" + specimen + "' (mono3, mono5, seg4-3, seg4.5-3, seg5-3)");
  t.label = specimen;
  // Snapshots every tenth of the stroke: the confinement validation over the stroke (`report`).
  auto every_tenth = [&t] {
    t.snapshot_strokes.clear();
    for (int k = 0; k <= 10; ++k) t.snapshot_strokes.push_back(t.stroke * k / 10);
  };
  if (size == "paper") {
    // The paper's 60 % (§2) in the bulk: a pour at 0.35 of Table 1's friction packs the bulk of
    // all five specimens at 0.60 +- 0.01 (seeds 1-3), against 0.57-0.58 at Table 1's; with the
    // walls' looser layers that is 0.52-0.56 overall, and 80 mm of specimen hold the grains of
    // about 0.55 (studies/packing.sh; docs/triaxial.md, "Packing").
    t.pour_friction_scale = 0.35;
    t.specimen.packing_fraction = 0.55;
    // Accelerations that move the load response, the volumetric strain and the confinement
    // validation less than another realisation does, the mean |E_zx| by up to about twice that
    // (studies/convergence.sh, docs/convergence.md): eq. 8's force ramped over 0.2 s instead of
    // 1 s, the stroke at 500 times 5 mm/min (inertial number up to about 5e-4). The paper's own
    // history: --set confine.ramp_time=1 --set shear.rate_scale=1.
    t.ramp_time = 0.2;
    t.rate_scale = 500;
    // In that study the peak overlap rose from 0.08 to 0.23-0.29 of the smaller radius between 3
    // and 6 mm of stroke, and in one run (seed 2) to 0.53 (0.4 at 7.2 mm): a membrane particle four
    // rings below the clamped top ring pressed ever harder against it as the membrane folds under
    // the clamp (about 8 N at 0.4, by Hertz), a steady pinch of soft particles, not an instability
    // (docs/triaxial.md).
    t.max_overlap = 0.6;
    every_tenth();  // the other defaults of triaxial_params are the paper's
  } else if (size == "quick") {
    t.specimen.mould_radius = 9.5e-3;
    t.specimen.amount = 40e-3;
    t.youngs_scale = 0.01;
    t.ramp_time = 0.1;
    t.hold_time = 0.02;
    t.max_hold_time = 0.5;
    t.rate_scale = 240;
    t.stroke = 5e-3;
    // The membrane is as stiff as the paper's but the glass 100x softer. Peak overlaps of the five
    // specimens: 0.10-0.18 of the smaller radius, and in seg4-3 a pair of membrane particles four
    // rings apart under the top clamp (folded, probably, as the platen came down) passed 0.2 by
    // 4e-5. A rounding change moves these peaks (the trajectories are chaotic).
    t.max_overlap = 0.3;
    every_tenth();
  } else {
    throw usage_error("unknown size '" + size + "' (quick, paper)");
  }
  return c;
}

/// The --help text of `run`: every key with its default.
inline std::string config_help() {
  const run_config d;
  std::ostringstream s;
  s << "Config file keys (TOML; sections before the dot), with their defaults (the paper's):\n";
  for (const auto& k : config_keys())
    s << format("  %-32s %-14s %s%s\n", k.name.c_str(), k.show(d).c_str(), k.help.c_str(),
                k.unit.empty() || k.unit == "-" ? "" : (" [" + k.unit + "]").c_str());
  s << "  [[specimen.layers]]              bottom to top, each with diameter [m], diameter_max [m]\n"
       "                                   (0: mono-disperse) and share (of the amount; shares add to 1);\n"
       "                                   default one layer of 3 mm beads\n";
  return s.str();
}

}  // namespace granulartriax::tool
