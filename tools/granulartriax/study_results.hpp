// SPDX-License-Identifier: MIT
// What `granulartriax study` aggregates from its finished runs: per run the peak and end state,
// E50 and the dilatancy angle (analysis/strength_envelope.hpp on record.csv's shear rows); per
// specimen and seed the Mohr–Coulomb envelope over the confining pressures; per specimen the
// envelope's mean across the seeds with a 95 % confidence interval.
#pragma once

#include <granulartriax/core/types.hpp>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// A run of a study, as the study names it.
struct study_run {
  std::string name;      ///< its folder under the study's and its label
  std::string specimen;  ///< the preset
  real pressure = 0;     ///< the confining pressure it was given [Pa]
  std::uint64_t seed = 1;
  std::string folder;  ///< where its record.csv is
};

/// Writes strength.csv (per run), envelope.csv (per specimen and seed, and across the seeds) and
/// study.md into `out_dir`; `settings` is a Markdown paragraph on what the study ran. Returns
/// study.md's text. A run whose record has too little shear for a measure gets NaN there with
/// the reason in strength.csv's `notes`; a specimen with fewer than two pressures gets no envelope.
/// Throws io_error when a record cannot be read or a file cannot be written.
std::string write_study_results(const std::vector<study_run>& runs, const std::string& out_dir,
                                const std::string& settings);

}  // namespace granulartriax::tool
