// SPDX-License-Identifier: MIT
// The analyses behind `granulartriax strain` and `granulartriax pressure`, callable with a plain
// request, so that `granulartriax report` runs exactly what the subcommands run.
#pragma once

#include "tool_support.hpp"

#include <granulartriax/analysis/membrane_pressure.hpp>
#include <granulartriax/analysis/sample_statistics.hpp>

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// What `granulartriax strain` computes (its options, one field each).
struct strain_request {
  std::string reference, current, output;
  particle_input input;
  real max_aspect_ratio = 5;
  std::string estimator = "element-average";  ///< or "gradient-average"
  std::string weighting = "unweighted";       ///< or "volume"
  std::vector<std::int32_t> exclude_species;
  std::optional<std::int64_t> reference_timestep, current_timestep;  ///< LIGGGHTS dump frames
  std::string component = "zx";
  std::string histogram;  ///< CSV path, empty: none
  std::size_t histogram_bins = 40;
  std::string histogram_of = "signed";  ///< or "magnitude"
  std::string histogram_range;          ///< "LO,HI", empty: the values' range
  std::string slice;                    ///< CSV path, empty: none
  std::string vtu;                      ///< VTU path of the current particles with their strain, empty: none
  std::string slice_grid = "101x101";
};

/// What a strain run found: the per-species statistics of the requested component.
struct strain_outcome {
  std::string estimator;
  std::size_t particles = 0;  ///< in the mesh
  std::size_t flagged = 0;    ///< without an estimate
  std::vector<analysis::species_summary> by_species;
};

/// Runs the strain analysis of `r`, writes its files, prints its report to `out`.
strain_outcome run_strain(const strain_request& r, std::ostream& out);

/// What `granulartriax pressure` computes.
struct pressure_request {
  std::string contacts, snapshot, output;  ///< output: stem of STEM.csv and STEM.vtu
  particle_input input;
  contact_input contact_format;
  std::optional<std::int32_t> membrane_species;
  std::optional<std::int64_t> timestep;          ///< frame of a LIGGGHTS particle dump
  std::optional<std::int64_t> contact_timestep;  ///< frame of a LIGGGHTS contact dump
  std::size_t theta_bins = 24, z_bins = 12;
  std::string axis, z_range;  ///< "X,Y" and "ZMIN,ZMAX", empty: from the data
  real theta_origin = 0;
  std::optional<real> confinement_force, bond_pull, target_pressure;
};

/// What a pressure reconstruction found.
struct pressure_outcome {
  analysis::membrane_pressure mesh;
  real min_pressure = 0, max_pressure = 0;  ///< over the elements [Pa]
  std::size_t membrane_contacts = 0;        ///< membrane-specimen contacts used
  real contact_outward = 0;                 ///< radial contact force on the membrane, outward [N]
};

/// Runs the pressure reconstruction of `r`, writes its files, prints its report to `out`.
pressure_outcome run_pressure(const pressure_request& r, std::ostream& out);

}  // namespace granulartriax::tool
