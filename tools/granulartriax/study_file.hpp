// SPDX-License-Identifier: MIT
// The study file of `granulartriax study STUDY.toml`: which specimens, confining pressures and
// seeds make its runs, and what every run shares. Read strictly: the file, line and key of
// anything wrong.
#pragma once

#include "config_reader.hpp"
#include "realisations.hpp"
#include "run_config.hpp"
#include "tool_support.hpp"

#include <granulartriax/core/error.hpp>

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// The most runs a study expands into: beyond it a typo (a pressure list of 10,000) rather than a study.
inline constexpr std::size_t max_study_runs = 10000;

/// A study as its file gives it.
struct study_plan {
  std::string file;                    ///< the study file, as given
  std::string output;                  ///< the study's folder: one sub-folder per run
  std::string size = "quick";          ///< the presets' size: quick or paper
  std::string config_path;             ///< a run config every run starts from (after the preset), or ""
  std::string config_text;             ///< its content
  std::vector<std::string> specimens;  ///< presets (mono3, mono5, seg4-3, seg4.5-3, seg5-3)
  std::vector<real> pressures;         ///< confining pressures [Pa]
  std::vector<std::uint64_t> seeds{first_seed};
  int jobs = 0;                        ///< runs at once (0: the cores over `threads`)
  int threads = 1;                     ///< threads per run
  std::vector<std::string> set;        ///< KEY=VALUE run-config keys set on every run
  std::vector<std::string> set_where;  ///< FILE:LINE of each
};

/// The name of a confining pressure in run names: "100kPa", "12.5kPa".
[[nodiscard]] inline std::string pressure_name(real pressure) { return format("%gkPa", 1e-3 * pressure); }

/// The run of `specimen` at `pressure` with `seed`: its folder and label ("mono3-100kPa",
/// "mono3-100kPa-seed2"; realisation_name's suffix, so `report` groups the seeds).
[[nodiscard]] inline std::string study_run_name(const std::string& specimen, real pressure,
                                                std::uint64_t seed) {
  return realisation_name(specimen + "-" + pressure_name(pressure), seed);
}

namespace detail {

/// The array of `key`, every element checked by `each(element, index)`; refuses an empty one.
template <class Each>
void read_study_array(const std::string& file, const std::string& key, const toml::node& n, Each&& each) {
  const toml::array* a = n.as_array();
  if (!a)
    throw config_error(detail::where(file, n) + ": " + key + " must be an array, got " +
                       detail::type_name(n));
  if (a->empty()) throw config_error(detail::where(file, n) + ": " + key + " is empty");
  if (a->size() > max_study_runs)
    throw config_error(detail::where(file, n) + ": " + key + " has more than " +
                       std::to_string(max_study_runs) + " entries");
  for (std::size_t k = 0; k < a->size(); ++k) each((*a)[k], k);
}

[[nodiscard]] inline std::string study_string(const std::string& file, const std::string& key,
                                              const toml::node& n) {
  const auto v = n.value<std::string>();
  if (!n.is_string() || !v)
    throw config_error(detail::where(file, n) + ": " + key + " must be a string, got " +
                       detail::type_name(n));
  if (v->empty()) throw config_error(detail::where(file, n) + ": " + key + " is empty");
  if (v->size() > max_path_bytes)
    throw config_error(detail::where(file, n) + ": " + key + " is longer than " +
                       std::to_string(max_path_bytes) + " bytes");
  return *v;
}

[[nodiscard]] inline long long study_integer(const std::string& file, const std::string& key,
                                             const toml::node& n, long long lo, long long hi) {
  const auto v = n.value<long long>();
  if (!n.is_integer() || !v)
    throw config_error(detail::where(file, n) + ": " + key + " must be an integer, got " +
                       detail::type_name(n));
  if (*v < lo || *v > hi)
    throw config_error(detail::where(file, n) + ": " + key + " must lie in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "], got " + std::to_string(*v));
  return *v;
}

}  // namespace detail

/// Reads the study file `path`. Throws io_error when it cannot be read, config_error naming the
/// file, line and key of a syntax error, an unknown key, a wrong type, an impossible or repeated
/// value, a `set` of a key the study gives itself, or a run config that its own reader refuses.
[[nodiscard]] inline study_plan read_study_file(const std::string& path) {
  study_plan p;
  p.file = path;
  const std::string text = read_bounded_text(path, max_config_bytes, "study");
  const toml::table t = parse_toml_text(text, path);
  p.output = std::filesystem::path(path).stem().string();
  for (const auto& [key, value] : t) {
    const std::string k(key.str());
    if (k == "output") {
      p.output = detail::study_string(path, k, value);
    } else if (k == "size") {
      p.size = detail::study_string(path, k, value);
      if (p.size != "quick" && p.size != "paper")
        throw config_error(detail::where(path, value) + ": size must be \"quick\" or \"paper\", got \"" +
                           p.size + "\"");
    } else if (k == "config") {
      const std::filesystem::path given = detail::study_string(path, k, value);
      // Relative to the study file, so that a study and its config move together.
      p.config_path =
          (given.is_absolute() ? given : std::filesystem::path(path).parent_path() / given).string();
      try {
        p.config_text = read_config_text(p.config_path);
      } catch (const std::exception& e) {
        throw config_error(detail::where(path, value) + ": config: " + e.what());
      }
    } else if (k == "specimens") {
      detail::read_study_array(path, k, value, [&](const toml::node& e, std::size_t) {
        const std::string name = detail::study_string(path, k, e);
        if (std::find(paper_specimens().begin(), paper_specimens().end(), name) == paper_specimens().end())
          throw config_error(detail::where(path, e) + ": specimens: unknown preset \"" + name +
                             "\" (mono3, mono5, seg4-3, seg4.5-3, seg5-3; `config` gives another specimen)");
        if (std::find(p.specimens.begin(), p.specimens.end(), name) != p.specimens.end())
          throw config_error(detail::where(path, e) + ": specimens: \"" + name + "\" is given twice");
        p.specimens.push_back(name);
      });
    } else if (k == "pressures") {
      detail::read_study_array(path, k, value, [&](const toml::node& e, std::size_t) {
        real v = 0;
        if (const std::string m = detail::real_from(e, v, detail::check::positive); !m.empty())
          throw config_error(detail::where(path, e) + ": pressures " + m);
        for (const real q : p.pressures)
          if (pressure_name(q) == pressure_name(v))
            throw config_error(detail::where(path, e) + ": pressures: " + pressure_name(v) +
                               " is given twice");
        p.pressures.push_back(v);
      });
    } else if (k == "seeds") {
      p.seeds.clear();
      detail::read_study_array(path, k, value, [&](const toml::node& e, std::size_t) {
        const auto s = static_cast<std::uint64_t>(detail::study_integer(path, k, e, 1, 1LL << 53));
        if (std::find(p.seeds.begin(), p.seeds.end(), s) != p.seeds.end())
          throw config_error(detail::where(path, e) + ": seeds: " + std::to_string(s) + " is given twice");
        p.seeds.push_back(s);
      });
    } else if (k == "jobs") {
      p.jobs = static_cast<int>(detail::study_integer(path, k, value, 1, 64));
    } else if (k == "threads") {
      p.threads = static_cast<int>(detail::study_integer(path, k, value, 1, max_threads));
    } else if (k == "set") {
      detail::read_study_array(path, k, value, [&](const toml::node& e, std::size_t) {
        const std::string s = detail::study_string(path, k, e);
        const std::string key_of_set = s.substr(0, s.find('='));
        const auto trimmed = key_of_set.substr(0, key_of_set.find_last_not_of(" \t") + 1);
        for (const char* own : {"confine.pressure", "specimen.seed", "label", "output", "threads"})
          if (trimmed == own)
            throw config_error(detail::where(path, e) + ": set: " + trimmed +
                               " is the study's own (pressures, seeds, the run names, output, threads)");
        p.set.push_back(s);
        p.set_where.push_back(detail::where(path, e));
      });
    } else {
      throw config_error(detail::where(path, value) + ": unknown key '" + k +
                         "' (output, size, config, specimens, pressures, seeds, jobs, threads, set)");
    }
  }
  if (p.specimens.empty()) throw config_error(path + ": no specimens: give specimens = [\"mono3\", ...]");
  if (p.pressures.empty())
    throw config_error(path + ": no pressures: give pressures = [50e3, 100e3, 200e3] (Pa)");
  if (p.specimens.size() * p.pressures.size() * p.seeds.size() > max_study_runs)
    throw config_error(path + ": more than " + std::to_string(max_study_runs) + " runs");
  // Every run's config as its reader takes it: a bad `set` or config names its line here.
  for (const auto& name : p.specimens) {
    run_config c = preset(name, p.size);
    if (!p.config_path.empty()) apply_config(p.config_text, p.config_path, c);
    for (std::size_t k = 0; k < p.set.size(); ++k) try {
        apply_overrides({p.set[k]}, c);
      } catch (const std::exception& e) {
        throw config_error(p.set_where[k] + ": set: " + e.what());
      }
  }
  return p;
}

}  // namespace granulartriax::tool
