// SPDX-License-Identifier: MIT
// results.md of `granulartriax report`: the tests' outcomes beside the paper's, with the commit
// and the settings that made them, for the README (tools/update-readme-results.sh) and for a
// reader of the folder.
#pragma once

#include <granulartriax/analysis/sample_statistics.hpp>
#include <granulartriax/core/types.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::tool {

/// One test as the report saw it.
struct specimen_outcome {
  std::string name;
  std::filesystem::path folder;  ///< holds run_summary.toml when a current tool ran it
  /// The confinement validation at each snapshot: (stroke [mm], deviation from the target [%]).
  std::vector<std::pair<real, real>> confinement;
  /// The grains' strain component from the first to the last snapshot, per species (empty: none).
  std::vector<analysis::species_summary> strain;
  /// particles_stroke_*.csv at the start of shearing and at the end (empty: fewer than two).
  std::filesystem::path first_snapshot, last_snapshot;
};

/// Writes `path`: the provenance (version, commit, how the tests were run, the settings they
/// share and those they do not), a table of every test (grains, h0, packing fraction beside the
/// paper's 60 %, peak deviatoric load, q and volumetric strain at the end, the confinement
/// validation at the start and the end of shearing beside the paper's 5 %), then `table_2`, the
/// report's Table 2 of mean |E| as markdown. Throws io_error naming a run_summary.toml it cannot
/// read. `left_out` (test, reason) are the tests the report could not analyse: named, with why,
/// so that the page never passes for the whole folder. `paper_summary`: the summary.csv of the
/// `granulartriax paper` command that ran the tests, for a line on their wall time (empty: none).
void write_results_markdown(const std::vector<specimen_outcome>& tests, const std::string& table_2,
                            const std::vector<std::pair<std::string, std::string>>& left_out,
                            const std::filesystem::path& paper_summary, const std::filesystem::path& path,
                            std::ostream& out);

}  // namespace granulartriax::tool
