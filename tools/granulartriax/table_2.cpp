// SPDX-License-Identifier: MIT
#include "table_2.hpp"

#include "tool_support.hpp"

#include <cmath>
#include <map>

namespace granulartriax::tool {

std::string diameter_mm(const analysis::species_summary& s) { return format("%.3g mm", 2e3 * s.mean_radius); }

std::string mean_se(real m, real se) {
  if (std::isnan(m)) return "–";
  return std::isnan(se) ? format("%.4f", m) : format("%.4f ± %.4f", m, se);
}

namespace {

namespace fs = std::filesystem;

// The rows of the paper's Table 2 (mean E_zx +- standard error: small, large, small - large).
struct paper_row {
  const char* label;
  real small, small_se, large, large_se, diff, diff_se;
};
const std::map<std::string, paper_row> paper_table_2{
    {"mono", {"Mono-sized (5 mm / 3 mm)", 0.026, 0.0005, 0.032, 0.0015, -0.006, 0.0016}},
    {"seg4-3", {"Segregated (4 mm / 3 mm)", 0.035, 0.0008, 0.022, 0.0014, 0.013, 0.0016}},
    {"seg4.5-3", {"Segregated (4.5 mm / 3 mm)", 0.035, 0.0008, 0.026, 0.0015, 0.009, 0.0017}},
    {"seg5-3", {"Segregated (5 mm / 3 mm)", 0.033, 0.0007, 0.027, 0.0015, 0.006, 0.0017}}};

/// The small and large sides of one row of Table 2.
struct table_row {
  std::string key;    ///< "mono" or the test's name
  std::string label;  ///< "Mono-sized (5 mm / 3 mm)", "seg5-3 (5 mm / 3 mm)"
  const analysis::species_summary* small = nullptr;
  const analysis::species_summary* large = nullptr;
};

/// Table 2's rows: the mono-disperse tests paired (smallest against largest grains), then every
/// test with more than one species (its smallest against its largest).
std::vector<table_row> table_rows(const std::vector<specimen_outcome>& tests) {
  std::vector<table_row> rows;
  const analysis::species_summary *mono_small = nullptr, *mono_large = nullptr;
  for (const auto& t : tests) {
    if (t.strain.size() != 1) continue;
    const auto* s = &t.strain.front();
    if (std::isnan(s->mean_radius)) continue;
    if (!mono_small || s->mean_radius < mono_small->mean_radius) mono_small = s;
    if (!mono_large || s->mean_radius > mono_large->mean_radius) mono_large = s;
  }
  if (mono_small && mono_large && mono_small->mean_radius < mono_large->mean_radius)
    rows.push_back({"mono",
                    "Mono-sized (" + diameter_mm(*mono_large) + " / " + diameter_mm(*mono_small) + ")",
                    mono_small, mono_large});
  for (const auto& t : tests) {
    if (t.strain.size() < 2) continue;
    const analysis::species_summary *small = nullptr, *large = nullptr;
    for (const auto& s : t.strain) {
      if (std::isnan(s.mean_radius)) continue;
      if (!small || s.mean_radius < small->mean_radius) small = &s;
      if (!large || s.mean_radius > large->mean_radius) large = &s;
    }
    if (small && large && small->mean_radius < large->mean_radius)
      rows.push_back(
          {t.name, t.name + " (" + diameter_mm(*large) + " / " + diameter_mm(*small) + ")", small, large});
  }
  return rows;
}

}  // namespace

/// Writes table2.md and table2.csv: the paper's Table 2 from the tests, signed means and means
/// of magnitudes, with the paper's values beside the rows that match its specimens. Returns the
/// section of the means of magnitudes, for results.md.
std::string write_table_2(const std::vector<specimen_outcome>& tests, const std::string& component,
                          const std::string& estimator, const fs::path& out_dir, std::ostream& out) {
  const auto rows = table_rows(tests);
  const std::string E = "E_" + component;
  std::string md = "# Table 2: mean " + E + " of the small and the large grains\n\n";
  md += "Mean ± standard error (standard deviation / sqrt(n)) over the particles with a strain estimate; the "
        "difference's error is the root sum of squares. `granulartriax report` on the tests' snapshots, from "
        "the "
        "start of shearing to the last snapshot; strain estimator " +
        estimator +
        (estimator == "element-average" ? " (the mean of the element Green strains, the paper's)"
                                        : " (the Green strain of the mean deformation gradient)") +
        ".\n";
  std::string csv =
      "assembly,statistic,small_mean,small_se,large_mean,large_se,difference,difference_se,small_particles,"
      "large_particles\n";
  std::size_t magnitudes_at = 0;
  for (const bool magnitude : {false, true}) {
    if (magnitude) magnitudes_at = md.size();
    md += magnitude ? "\n## Means of |" + E + "|\n\n" : "\n## Means of signed " + E + "\n\n";
    md += "| assembly | " + E + " small | " + E + " large | difference (small - large) |";
    const bool with_paper = component == "zx";
    md += with_paper ? " paper: small | paper: large | paper: difference |\n|---|---|---|---|---|---|---|\n"
                     : "\n|---|---|---|---|\n";
    for (const auto& r : rows) {
      const auto& s = magnitude ? r.small->magnitudes : r.small->signed_values;
      const auto& l = magnitude ? r.large->magnitudes : r.large->signed_values;
      const auto d = analysis::difference(s, l);
      md += "| " + r.label + " | " + mean_se(s.mean, s.standard_error) + " | " +
            mean_se(l.mean, l.standard_error) + " | " + mean_se(d.value, d.standard_error) + " |";
      if (with_paper) {
        if (const auto p = paper_table_2.find(r.key); p != paper_table_2.end())
          md += " " + mean_se(p->second.small, p->second.small_se) + " | " +
                mean_se(p->second.large, p->second.large_se) + " | " +
                mean_se(p->second.diff, p->second.diff_se) + " |";
        else
          md += " | | |";
      }
      md += "\n";
      csv += r.label + (magnitude ? ",magnitude," : ",signed,");
      for (const real v : {s.mean, s.standard_error, l.mean, l.standard_error, d.value, d.standard_error}) {
        append_real(csv, v);
        csv += ',';
      }
      csv += std::to_string(s.count) + ',' + std::to_string(l.count) + '\n';
    }
  }
  const std::string magnitudes = md.substr(magnitudes_at);
  md += "\n## Per test and species\n\n| test | species | mean diameter | particles | signed " + E + " | |" +
        E + "| |\n|---|---|---|---|---|---|\n";
  for (const auto& t : tests) {
    if (t.strain.empty()) continue;
    for (const auto& s : t.strain)
      md += "| " + t.name + " | " + std::to_string(s.species) + " | " + diameter_mm(s) + " | " +
            std::to_string(s.signed_values.count) + " | " +
            mean_se(s.signed_values.mean, s.signed_values.standard_error) + " | " +
            mean_se(s.magnitudes.mean, s.magnitudes.standard_error) + " |\n";
  }
  if (rows.empty())
    md += "\n(No row: Table 2 needs two mono-disperse tests of different grain sizes or a test with two "
          "sizes.)\n";
  write_text_file((out_dir / "table2.md").string(), md);
  write_text_file((out_dir / "table2.csv").string(), csv);
  out << "Table 2 (" << rows.size() << " rows) written to " << (out_dir / "table2.md").string()
      << " and table2.csv\n";
  return "Table 2, mean |" + E +
         "| from the start of shearing to the last snapshot, mean ± standard error:\n" +
         magnitudes.substr(magnitudes.find("\n\n| assembly") + 1);
}

}  // namespace granulartriax::tool
