// SPDX-License-Identifier: MIT
// Realisations: the same specimen poured with other insertion seeds (`paper --seeds`). Their
// folders are named NAME (seed 1) and NAME-seedK; `report` groups them, gives every measure's mean
// and spread across the seeds, and tests the paper's findings (§4) against that spread.
#pragma once

#include "results_markdown.hpp"

#include "tool_support.hpp"

#include <granulartriax/analysis/sample_statistics.hpp>
#include <granulartriax/core/types.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// The seed of a specimen's first realisation: the preset's, so that `paper` without --seeds and
/// `paper --seeds 1` write the same runs.
inline constexpr std::uint64_t first_seed = 1;

/// The folder and label of `specimen`'s realisation with `seed`: NAME for the first seed,
/// NAME-seedK for seed K.
[[nodiscard]] inline std::string realisation_name(const std::string& specimen, std::uint64_t seed) {
  return seed == first_seed ? specimen : specimen + "-seed" + std::to_string(seed);
}

/// The --set that gives a run `seed` ("specimen.seed=K"), none for the first seed (the preset's).
[[nodiscard]] inline std::optional<std::string> seed_override(std::uint64_t seed) {
  if (seed == first_seed) return std::nullopt;
  return "specimen.seed=" + std::to_string(seed);
}

/// The specimen and seed a folder name stands for: ("mono3", 2) for "mono3-seed2", (name, 1) for a
/// name without the suffix.
struct realisation_of_name {
  std::string specimen;
  std::uint64_t seed = first_seed;
};
[[nodiscard]] realisation_of_name parse_realisation_name(const std::string& name);

/// "mean ± sd" of a sample across realisations in `fmt` after `scale`; the mean alone for one
/// value, "–" for none.
[[nodiscard]] inline std::string mean_sd(const analysis::sample_summary& s, const char* fmt, real scale = 1) {
  if (s.count == 0) return "–";
  std::string t = format(fmt, scale * s.mean);
  if (s.count > 1) {
    std::string spread = format(fmt, scale * s.standard_deviation);
    if (spread.front() == '+') spread.erase(0, 1);
    t += " ± " + spread;
  }
  return t;
}

/// "mean ± h" with h the 95 % confidence half-width of the mean, Student's t times the standard
/// error; as mean_sd for one value or none.
[[nodiscard]] inline std::string mean_ci95(const analysis::sample_summary& s, const char* fmt,
                                           real scale = 1) {
  if (s.count < 2) return mean_sd(s, fmt, scale);
  std::string spread = format(fmt, scale * analysis::student_t_95(s.count - 1) * s.standard_error);
  if (spread.front() == '+') spread.erase(0, 1);
  return format(fmt, scale * s.mean) + " ± " + spread;
}

/// Writes realisations.md and realisations.csv into `out_dir` and returns their markdown for
/// results.md: per specimen, the number of seeds and the mean ± standard deviation across them of
/// the bulk packing, the peak deviatoric load, q and the volumetric strain at the end and the
/// worst confinement deviation; Table 2 across the seeds; the paper's findings, each with its
/// measure, the mean across seeds, its standard error, t and whether it is reproduced at 95 %.
/// `membrane_species` tells the membrane particles in the snapshots (the bulging by half).
/// Throws io_error naming a file it cannot read.
std::string write_realisations(const std::vector<specimen_outcome>& tests, std::int32_t membrane_species,
                               const std::string& component, const std::filesystem::path& out_dir,
                               std::ostream& out);

}  // namespace granulartriax::tool
