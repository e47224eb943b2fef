// SPDX-License-Identifier: MIT
#include "provenance.hpp"

#include "source_commit.hpp"  // generated at build time (cmake/source_commit.cmake)

#include <granulartriax/core/version.hpp>

#include <filesystem>

namespace granulartriax::tool {

const char* source_commit() { return GRANULARTRIAX_SOURCE_COMMIT; }

void write_run_summary(const std::string& folder, const run_config& c, const run_invocation& invocation,
                       const triaxial::triaxial_summary& s, const triaxial::record_row& last) {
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
  t += "grains = " + std::to_string(s.grains) + "\n";
  t += "membrane_particles = " + std::to_string(s.membrane_particles) + "\n";
  t += "bonds = " + std::to_string(s.bonds) + "\n";
  t += "time_step = " + show_real(s.time_step) + "  # [s]\n";
  t += "initial_height = " + show_real(s.initial_height) + "  # h0 [m]\n";
  t += "initial_radius = " + show_real(s.initial_radius) + "  # r0 [m]\n";
  t += "packing_fraction = " + show_real(s.packing_fraction) + "  # grain volume / (pi R^2 h0)\n";
  t += "bulk_packing_fraction = " + show_real(s.bulk_packing_fraction) +
       "  # 2 mean diameters inside the walls\n";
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

  t += "\n[settings]\n";
  for (const auto& k : config_keys())
    if (k.name != "output") t += k.name + " = " + k.show(c) + "\n";
  t += "specimen.layers = [";
  for (std::size_t k = 0; k < c.test.specimen.layers.size(); ++k) {
    const auto& L = c.test.specimen.layers[k];
    t += std::string(k ? ", " : "") + "{diameter = " + show_real(L.diameter) +
         ", diameter_max = " + show_real(L.diameter_max) + ", share = " + show_real(L.share) + "}";
  }
  t += "]\n";
  write_text_file((std::filesystem::path(folder) / run_summary_file).string(), t);
}

}  // namespace granulartriax::tool
