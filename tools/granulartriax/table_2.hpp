// SPDX-License-Identifier: MIT
// Table 2 of the paper from the tests `granulartriax report` analysed: per assembly the mean strain
// of the small and the large grains and their difference, signed and in magnitude, with the
// paper's values beside its specimens' rows.
#pragma once

#include "results_markdown.hpp"

#include <granulartriax/analysis/sample_statistics.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// "3 mm": the mean diameter of a species.
[[nodiscard]] std::string diameter_mm(const analysis::species_summary& s);

/// "m ± se" (4 decimals), "m" when se is NaN (one value), "–" when m is NaN (none).
[[nodiscard]] std::string mean_se(real m, real se);

/// Writes table2.md and table2.csv into `out_dir`: the mono-disperse tests paired (smallest
/// against largest grains), then every test with more than one species (its smallest against its
/// largest), for the signed means and the means of magnitudes of `component`, with the paper's
/// values beside the rows that match its specimens. Returns the section of the means of
/// magnitudes, for results.md.
std::string write_table_2(const std::vector<specimen_outcome>& tests, const std::string& component,
                          const std::string& estimator, const std::filesystem::path& out_dir,
                          std::ostream& out);

}  // namespace granulartriax::tool
