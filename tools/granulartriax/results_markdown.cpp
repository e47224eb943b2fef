// SPDX-License-Identifier: MIT
#include "results_markdown.hpp"

#include "provenance.hpp"
#include "tool_support.hpp"

#include <granulartriax/io/detail/csv_table.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

namespace granulartriax::tool {

namespace {

// The paper's packing fraction (§2: "a packing density of 60 %") and its confinement criterion
// (§3.4: the reconstructed pressure within 5 % of the applied one).
constexpr real paper_packing_fraction = 0.60;
constexpr real paper_confinement_tolerance_percent = 5;

// The settings a reader needs to tell one main job from another, in this order.
const char* const key_settings[] = {"material.glass_youngs_scale",
                                    "time.time_step_fraction",
                                    "shear.loading_rate",
                                    "shear.rate_scale",
                                    "shear.stroke",
                                    "confine.model",
                                    "confine.pressure",
                                    "confine.ramp_time",
                                    "checks.max_overlap"};

/// The line of results.md on the runs' wall time, from the summary.csv that `granulartriax paper`
/// writes beside the test folders (its wall_seconds; 0 for a run finished by an earlier command);
/// "" without the file or a run of this command.
std::string wall_time_line(const std::filesystem::path& summary) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(summary, ec)) return "";
  io::detail::csv_table t(summary.string(), "specimen,...,wall_seconds,status");
  const std::size_t wall = t.require("wall_seconds");
  real least = 0, most = 0, total = 0;
  std::size_t runs = 0, earlier = 0;
  while (t.next()) {
    const real w = t.real_at(wall);
    if (!(w > 0)) {
      ++earlier;
      continue;
    }
    least = runs == 0 ? w : std::min(least, w);
    most = std::max(most, w);
    total += w;
    ++runs;
  }
  if (runs == 0) return "";
  return format(
      "Wall time (`paper`'s summary.csv): %zu runs of %.1f to %.1f minutes on one thread each, %.0f minutes "
      "in "
      "all%s.\n",
      runs, least / 60, most / 60, total / 60,
      earlier ? format(" (and %zu run%s finished by an earlier command)", earlier, earlier == 1 ? "" : "s")
                    .c_str()
              : "");
}

std::string or_dash(const std::optional<real>& v, const char* fmt, real scale = 1) {
  return v ? format(fmt, scale * *v) : std::string("–");
}

}  // namespace

void write_results_markdown(const std::vector<specimen_outcome>& tests, const std::string& table_2,
                            const std::vector<std::pair<std::string, std::string>>& left_out,
                            const std::filesystem::path& paper_summary, const std::filesystem::path& path,
                            std::ostream& out) {
  std::vector<std::optional<run_summary>> summaries;
  for (const auto& t : tests) summaries.push_back(read_run_summary(t.folder));

  std::string md = "<!-- Written by `granulartriax report`; run it again rather than edit this. -->\n";
  // Provenance: the commits, and how the tests were run.
  std::set<std::string> commits, versions, sizes;
  std::size_t without = 0;
  for (const auto& s : summaries) {
    if (!s) {
      ++without;
      continue;
    }
    commits.insert(s->provenance("commit"));
    versions.insert(s->provenance("version"));
    sizes.insert(s->provenance("size"));
  }
  auto joined = [](const std::set<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + ("`" + x + "`");
    return s;
  };
  md += "\nMade by granulartriax " + joined(versions) + " at commit " + joined(commits) + ", size " +
        joined(sizes) + " (every setting of a test is in its run_summary.toml).";
  if (without)
    md += format(
        " %zu of the %zu tests have no run_summary.toml (written by an earlier tool, or not finished).",
        without, tests.size());
  md += "\n";
  if (!paper_summary.empty()) md += wall_time_line(paper_summary);
  // The settings all tests share, then those that differ.
  const run_summary* first = nullptr;
  for (const auto& s : summaries)
    if (s && !first) first = &*s;
  if (first) {
    std::string shared, differing;
    for (const char* key : key_settings) {
      const std::string v = first->setting(key);
      bool same = true;
      for (const auto& s : summaries)
        if (s && s->setting(key) != v) same = false;
      std::string& list = same ? shared : differing;
      list += (list.empty() ? "`" : ", `") + std::string(key) + (same ? " = " + v : std::string()) + "`";
    }
    md += "Settings: " + shared + (differing.empty() ? "" : "; differing between the tests: " + differing) +
          ".\n";
  }

  md +=
      format("\n| specimen | grains | h0 [mm] | packing fraction (paper: %.2f) | in the bulk | peak "
             "deviatoric load [N] | "
             "q at the "
             "end [kPa] | volumetric strain at the end | membrane pressure from the contacts, start → end of "
             "shearing (paper: within %g %%) |\n|---|---|---|---|---|---|---|---|---|\n",
             paper_packing_fraction, paper_confinement_tolerance_percent);
  for (std::size_t k = 0; k < tests.size(); ++k) {
    const auto& s = summaries[k];
    auto r = [&](const char* key) { return s ? s->result(key) : std::nullopt; };
    std::string confinement = "–";
    if (!tests[k].confinement.empty())
      confinement = format("%+.1f %% → %+.1f %% (at %.1f mm)", tests[k].confinement.front().second,
                           tests[k].confinement.back().second, tests[k].confinement.back().first);
    md += "| " + tests[k].name + " | " + or_dash(r("grains"), "%.0f") + " | " +
          or_dash(r("initial_height"), "%.2f", 1e3) + " | " + or_dash(r("packing_fraction"), "%.3f") + " | " +
          or_dash(r("bulk_packing_fraction"), "%.3f") + " | " + or_dash(r("peak_deviatoric_load"), "%.1f") +
          " | " + or_dash(r("final_deviatoric_stress"), "%.1f", 1e-3) + " | " +
          or_dash(r("final_volumetric_strain"), "%.4f") + " | " + confinement + " |\n";
  }
  if (!left_out.empty()) {
    md += format("\n**Left out:** %zu test%s the report could not analyse:", left_out.size(),
                 left_out.size() == 1 ? "" : "s");
    for (std::size_t k = 0; k < left_out.size(); ++k)
      md += (k == 0 ? " " : "; ") + left_out[k].first + " (" + left_out[k].second + ")";
    md += ".\n";
  }
  md += "\n" + table_2;
  write_text_file(path.string(), md);
  out << "results written to " << path.string() << "\n";
}

}  // namespace granulartriax::tool
