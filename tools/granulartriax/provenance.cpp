// SPDX-License-Identifier: MIT
#include "provenance.hpp"

#include "source_commit.hpp"  // generated at build time (cmake/source_commit.cmake)

#include <granulartriax/core/version.hpp>

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace granulartriax::tool {

const char* source_commit() { return GRANULARTRIAX_SOURCE_COMMIT; }

void write_run_summary(const std::string& folder, const run_config& c, const run_invocation& invocation,
                       const triaxial::triaxial_summary& s, const triaxial::record_row& last,
                       triaxial::stage last_stage) {
  using detail::show_real;
  using detail::toml_quoted;
  std::string t =
      "# Written by granulartriax at the end of the test: what made it ([provenance], [settings])\n"
      "# and what it measured ([result], SI units). `granulartriax report` reads it.\n\n[provenance]\n";
  t += "version = " + toml_quoted(version_string) + "\n";
  t += "commit = " + toml_quoted(source_commit()) + "\n";
  t += "preset = " + toml_quoted(invocation.specimen) + "\n";
  t += "size = " + toml_quoted(invocation.size) + "\n";
  t += "config = " + toml_quoted(invocation.config_path) + "\n";
  t += "threads = " + std::to_string(c.test.threads) + "\n";

  t += "\n[result]\n";
  t += "last_stage = " + toml_quoted(triaxial::stage_name(last_stage)) + "  # shear: the whole test\n";
  t += "grains = " + std::to_string(s.grains) + "\n";
  t += "membrane_particles = " + std::to_string(s.membrane_particles) + "\n";
  t += "bonds = " + std::to_string(s.bonds) + "\n";
  t += "time_step = " + show_real(s.time_step) + "  # [s]\n";
  t += "initial_height = " + show_real(s.initial_height) + "  # h0 [m]\n";
  t += "initial_radius = " + show_real(s.initial_radius) + "  # r0 [m]\n";
  t += "packing_fraction = " + show_real(s.packing_fraction) + "  # grain volume / (pi R^2 h0)\n";
  t += "bulk_packing_fraction = " + show_real(s.bulk_packing_fraction) +
       "  # 2 mean diameters inside the walls\n";
  t += "consolidated_radial_stress = " + show_real(s.consolidated_radial_stress) +
       "  # [Pa] on the mould's wall, before confinement\n";
  t += "consolidated_axial_stress = " + show_real(s.consolidated_axial_stress) +
       "  # [Pa] on the bottom platen, before confinement\n";
  t += "mean_diameter = " + show_real(s.mean_diameter) + "  # [m]\n";
  t += "peak_deviatoric_load = " + show_real(s.peak_deviatoric_load) + "  # [N]\n";
  t += "final_stroke = " + show_real(last.stroke) + "  # [m]\n";
  t += "final_deviatoric_stress = " + show_real(last.deviatoric_stress) + "  # q [Pa]\n";
  t += "final_volumetric_strain = " + show_real(last.volumetric_strain) + "\n";
  t += "max_inertial_number = " + show_real(s.max_inertial_number) + "\n";
  t += "peak_overlap_ratio = " + show_real(s.peak_overlap_ratio) + "\n";
  t += "warnings = [";
  for (std::size_t k = 0; k < s.warnings.size(); ++k) t += (k ? ", " : "") + toml_quoted(s.warnings[k]);
  t += "]\n";

  t += "\n[settings]\n" + settings_text(c);
  write_text_file((std::filesystem::path(folder) / run_summary_file).string(), t);
}

std::string settings_text(const run_config& c) {
  using detail::show_real;
  std::string t;
  for (const auto& k : config_keys())
    if (k.name != "output") t += k.name + " = " + k.show(c) + "\n";
  t += "specimen.layers = [";
  for (std::size_t k = 0; k < c.test.specimen.layers.size(); ++k) {
    const auto& L = c.test.specimen.layers[k];
    t += std::string(k ? ", " : "") + "{diameter = " + show_real(L.diameter) +
         ", diameter_max = " + show_real(L.diameter_max) + ", share = " + show_real(L.share) + "}";
  }
  return t + "]\n";
}

std::optional<triaxial::stage> stage_of_name(const std::string& name) {
  for (auto s : {triaxial::stage::consolidate, triaxial::stage::membrane, triaxial::stage::confine,
                 triaxial::stage::shear})
    if (name == triaxial::stage_name(s)) return s;
  return std::nullopt;
}

std::optional<finished_run> read_finished_run(const std::string& folder, const run_config& c) {
  const auto path = std::filesystem::path(folder) / run_summary_file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string text = bytes.str();
  const auto at = text.find("\n[settings]\n");
  if (at == std::string::npos || text.substr(at + 12) != settings_text(c)) return std::nullopt;
  toml::table t;
  try {
    t = toml::parse(text, path.string());
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
  const toml::table* result = t["result"].as_table();
  if (!result) return std::nullopt;
  const auto& r = *result;
  finished_run f;
  const auto stage = stage_of_name(r["last_stage"].value_or(std::string()));
  if (!stage) return std::nullopt;
  f.last_stage = *stage;
  const auto real_of = [&r](const char* key) { return r[key].value_or(0.0); };
  const auto count_of = [&r](const char* key) {
    return static_cast<std::size_t>(std::max<std::int64_t>(0, r[key].value_or(std::int64_t{0})));
  };
  f.summary.grains = count_of("grains");
  f.summary.membrane_particles = count_of("membrane_particles");
  f.summary.bonds = count_of("bonds");
  f.summary.time_step = real_of("time_step");
  f.summary.initial_height = real_of("initial_height");
  f.summary.initial_radius = real_of("initial_radius");
  f.summary.packing_fraction = real_of("packing_fraction");
  f.summary.bulk_packing_fraction = real_of("bulk_packing_fraction");
  f.summary.consolidated_radial_stress = real_of("consolidated_radial_stress");
  f.summary.consolidated_axial_stress = real_of("consolidated_axial_stress");
  f.summary.mean_diameter = real_of("mean_diameter");
  f.summary.peak_deviatoric_load = real_of("peak_deviatoric_load");
  f.summary.max_inertial_number = real_of("max_inertial_number");
  f.summary.peak_overlap_ratio = real_of("peak_overlap_ratio");
  f.last.stroke = real_of("final_stroke");
  f.last.deviatoric_stress = real_of("final_deviatoric_stress");
  f.last.volumetric_strain = real_of("final_volumetric_strain");
  return f;
}

std::optional<run_summary> read_run_summary(const std::filesystem::path& folder) {
  const std::filesystem::path p = folder / run_summary_file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) return std::nullopt;
  try {
    return run_summary{toml::parse_file(p.string())};
  } catch (const toml::parse_error& e) {
    throw io_error(p.string(), static_cast<std::size_t>(e.source().begin.line), "",
                   std::string(e.description()));
  }
}

}  // namespace granulartriax::tool
