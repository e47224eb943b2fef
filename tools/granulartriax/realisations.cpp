// SPDX-License-Identifier: MIT
#include "realisations.hpp"

#include "provenance.hpp"
#include "table_2.hpp"
#include "tool_support.hpp"

#include <granulartriax/io/detail/csv_table.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <unordered_map>

namespace granulartriax::tool {

realisation_of_name parse_realisation_name(const std::string& name) {
  static const std::regex suffix(R"((.+)-seed([0-9]{1,15}))");
  std::smatch m;
  if (std::regex_match(name, m, suffix)) return {m[1].str(), std::stoull(m[2].str())};
  return {name, first_seed};
}

namespace {

namespace fs = std::filesystem;
constexpr real nan = std::numeric_limits<real>::quiet_NaN();

/// What one realisation measured.
struct measures {
  std::uint64_t seed = first_seed;
  real bulk_packing = nan, peak_load = nan, final_q = nan, final_volumetric = nan;  // [-], [N], [Pa], [-]
  real mean_load = nan;                         ///< the deviatoric load averaged over the shear stroke [N]
  real worst_confinement = nan;                 ///< largest |deviation| over the snapshots, with its sign [%]
  real small_strain = nan, large_strain = nan;  ///< mean |E| of the smallest and the largest grains
  real bulge_contrast = nan;  ///< radial displacement of the membrane, fine half - coarse half [m]
};

/// A specimen's realisations, by increasing seed.
struct specimen_group {
  std::string specimen;
  std::vector<measures> seeds;
  bool layered = false;  ///< more than one grain size (Table 2 within the specimen)
};

/// mean, standard deviation and standard error across seeds of the non-NaN values of `get`.
template <class Get>
analysis::sample_summary across(const specimen_group& g, Get get) {
  std::vector<real> v;
  for (const auto& m : g.seeds) v.push_back(get(m));
  return analysis::summarise(v);
}

/// The [result] values of a run_summary.toml; NaN for those it lacks (or without the file).
void read_results(const fs::path& folder, measures& m) {
  const auto summary = read_run_summary(folder);
  if (!summary) return;
  auto get = [&](const char* key) { return summary->result(key).value_or(nan); };
  m.bulk_packing = get("bulk_packing_fraction");
  if (!(m.bulk_packing > 0)) m.bulk_packing = nan;  // 0: no bulk region (a specimen a few grains wide)
  m.peak_load = get("peak_deviatoric_load");
  m.final_q = get("final_deviatoric_stress");
  m.final_volumetric = get("final_volumetric_strain");
}

/// The deviatoric load of record.csv averaged over the stroke of its shear rows (the trapezoid
/// rule over stroke): the paper's "load-bearing capacity" over the whole response, less noisy than
/// its peak [N]; NaN with fewer than two shear rows.
real mean_shear_load(const fs::path& record) {
  std::error_code ec;
  if (!fs::is_regular_file(record, ec)) return nan;
  io::detail::csv_table t(record.string(), "time,stage,step,stroke,...,deviatoric_load,...");
  const std::size_t stage = t.require("stage"), stroke = t.require("stroke"),
                    load = t.require("deviatoric_load");
  real area = 0, first = nan, last = nan, previous_load = nan;
  while (t.next()) {
    if (t.field(stage) != "shear") continue;
    const real x = t.real_at(stroke), f = t.real_at(load);
    if (!std::isnan(last)) area += 0.5 * (f + previous_load) * (x - last);
    if (std::isnan(first)) first = x;
    last = x;
    previous_load = f;
  }
  return last > first ? area / (last - first) : nan;
}

/// The membrane's outward radial displacement from `first` to `last` (particles of
/// `membrane_species`), averaged over its particles beside the half of the grain column with the
/// smaller grains minus that beside the half with the larger ones [m]; NaN for one grain size. The
/// axis is the vertical through the membrane's centroid in `first`; the halves split at the grain
/// column's mid-height in `first`.
real bulge_contrast(const fs::path& first, const fs::path& last, std::int32_t membrane_species) {
  const io::snapshot a = io::read_snapshot_csv(first.string()), b = io::read_snapshot_csv(last.string());
  std::unordered_map<particle_id, std::size_t> row_of;
  for (std::size_t k = 0; k < b.size(); ++k) row_of.emplace(b.id[k], k);
  real z_lo = std::numeric_limits<real>::infinity(), z_hi = -z_lo, cx = 0, cy = 0;
  std::size_t membrane = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a.species[k] == membrane_species) {
      cx += a.position[k].x();
      cy += a.position[k].y();
      ++membrane;
    } else {
      z_lo = std::min(z_lo, a.position[k].z());
      z_hi = std::max(z_hi, a.position[k].z());
    }
  if (membrane == 0 || !(z_hi > z_lo)) return nan;
  cx /= static_cast<real>(membrane);
  cy /= static_cast<real>(membrane);
  const real z_mid = 0.5 * (z_lo + z_hi);
  real radius_sum[2] = {0, 0}, shift_sum[2] = {0, 0};  // [0]: lower half, [1]: upper half
  std::size_t grains[2] = {0, 0}, rings[2] = {0, 0};
  for (std::size_t k = 0; k < a.size(); ++k) {
    const vec3& p = a.position[k];
    if (p.z() < z_lo || p.z() > z_hi) continue;
    const int half = p.z() >= z_mid ? 1 : 0;
    if (a.species[k] != membrane_species) {
      radius_sum[half] += a.radius[k];
      ++grains[half];
      continue;
    }
    const auto it = row_of.find(a.id[k]);
    if (it == row_of.end())
      throw io_error(last.string(), 0, "id",
                     "membrane particle " + std::to_string(a.id[k]) + " of " + first.string() +
                         " is missing");
    const vec3& q = b.position[it->second];
    shift_sum[half] += std::hypot(q.x() - cx, q.y() - cy) - std::hypot(p.x() - cx, p.y() - cy);
    ++rings[half];
  }
  if (grains[0] == 0 || grains[1] == 0 || rings[0] == 0 || rings[1] == 0) return nan;
  const real mean_radius[2] = {radius_sum[0] / static_cast<real>(grains[0]),
                               radius_sum[1] / static_cast<real>(grains[1])};
  // One grain size: no fine half (a 1 % margin keeps a mono specimen's sampling out).
  if (std::abs(mean_radius[0] - mean_radius[1]) < 0.01 * std::max(mean_radius[0], mean_radius[1])) return nan;
  const real shift[2] = {shift_sum[0] / static_cast<real>(rings[0]),
                         shift_sum[1] / static_cast<real>(rings[1])};
  return mean_radius[1] < mean_radius[0] ? shift[1] - shift[0] : shift[0] - shift[1];
}

std::vector<specimen_group> group_tests(const std::vector<specimen_outcome>& tests,
                                        std::int32_t membrane_species) {
  std::vector<specimen_group> groups;
  for (const auto& t : tests) {
    const auto [specimen, seed] = parse_realisation_name(t.name);
    auto g =
        std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.specimen == specimen; });
    if (g == groups.end()) g = groups.insert(groups.end(), specimen_group{specimen, {}, false});
    measures m;
    m.seed = seed;
    read_results(t.folder, m);
    m.mean_load = mean_shear_load(t.folder / "record.csv");
    for (const auto& [stroke, deviation] : t.confinement)
      if (std::isnan(m.worst_confinement) || std::abs(deviation) > std::abs(m.worst_confinement))
        m.worst_confinement = deviation;
    const analysis::species_summary *small = nullptr, *large = nullptr;
    for (const auto& s : t.strain) {
      if (std::isnan(s.mean_radius)) continue;
      if (!small || s.mean_radius < small->mean_radius) small = &s;
      if (!large || s.mean_radius > large->mean_radius) large = &s;
    }
    if (small) m.small_strain = small->magnitudes.mean;
    if (large) m.large_strain = large->magnitudes.mean;
    g->layered = g->layered || (small && large && small->mean_radius < large->mean_radius);
    if (!t.first_snapshot.empty() && !t.last_snapshot.empty())
      m.bulge_contrast = bulge_contrast(t.first_snapshot, t.last_snapshot, membrane_species);
    g->seeds.push_back(m);
  }
  for (auto& g : groups)
    std::sort(g.seeds.begin(), g.seeds.end(), [](const auto& a, const auto& b) { return a.seed < b.seed; });
  return groups;
}

const specimen_group* find_group(const std::vector<specimen_group>& groups, const std::string& name) {
  for (const auto& g : groups)
    if (g.specimen == name) return &g;
  return nullptr;
}

/// One of the paper's findings tested: `value` has the paper's sign when positive.
struct finding_row {
  std::string finding, measure;
  real value = nan, standard_error = nan, scale = 1;  ///< scale: SI to the unit shown
  const char* unit = "";
  std::size_t dof = 0;  ///< degrees of freedom of the seeds' spread (0: one realisation)
};

std::string verdict(const finding_row& f) {
  if (std::isnan(f.value)) return "not measured";
  if (f.dof == 0) return "one realisation: not tested";
  if (!(f.standard_error > 0)) return "no spread across the seeds: not tested";
  const real t = f.value / f.standard_error;
  const bool significant = std::abs(t) >= analysis::student_t_95(f.dof);
  if (f.value > 0) return significant ? "**reproduced** (95 %)" : "the paper's sign, not significant at 95 %";
  return significant ? "**not reproduced**: the opposite, significant at 95 %"
                     : "the opposite sign, not significant";
}

/// The difference a - b of two specimens' seed means, its standard error sqrt(SE_a^2 + SE_b^2) and
/// the conservative degrees of freedom min(n_a, n_b) - 1.
finding_row between(const std::string& finding, const std::string& measure, const analysis::sample_summary& a,
                    const analysis::sample_summary& b, real scale, const char* unit) {
  finding_row f{finding,
                measure,
                a.mean - b.mean,
                std::hypot(a.standard_error, b.standard_error),
                scale,
                unit,
                std::min(a.count, b.count) == 0 ? 0 : std::min(a.count, b.count) - 1};
  return f;
}

}  // namespace

std::string write_realisations(const std::vector<specimen_outcome>& tests, std::int32_t membrane_species,
                               const std::string& component, const fs::path& out_dir, std::ostream& out) {
  const auto groups = group_tests(tests, membrane_species);
  const std::string E = "|E_" + component + "|";
  std::size_t most = 0;
  for (const auto& g : groups) most = std::max(most, g.seeds.size());
  std::string md =
      "## Realisations\n\nEvery specimen poured with " +
      (most == 1 ? std::string("one seed: the spread between realisations is not measured") +
                       " (`paper --seeds 1,2,3` runs three)"
                 : "its seeds (`paper --seeds`); mean ± standard deviation across them") +
      ".\n\n| specimen | seeds | packing in the bulk | deviatoric load over the stroke, mean [N] | peak "
      "deviatoric load [N] | q at the end [kPa] | volumetric strain at the end | worst confinement deviation "
      "[%] |\n|---|---|---|---|---|---|---|---|\n";
  std::string csv = "specimen,seed,bulk_packing_fraction,mean_deviatoric_load,peak_deviatoric_load,"
                    "final_deviatoric_stress,final_volumetric_strain,"
                    "worst_confinement_percent,small_strain,large_strain,bulge_contrast\n";
  for (const auto& g : groups) {
    std::string seeds;
    for (const auto& m : g.seeds) {
      seeds += (seeds.empty() ? "" : ",") + std::to_string(m.seed);
      csv += g.specimen + ',' + std::to_string(m.seed);
      for (const real v : {m.bulk_packing, m.mean_load, m.peak_load, m.final_q, m.final_volumetric,
                           m.worst_confinement, m.small_strain, m.large_strain, m.bulge_contrast}) {
        csv += ',';
        if (!std::isnan(v)) append_real(csv, v);
      }
      csv += '\n';
    }
    md += "| " + g.specimen + " | " + seeds + " | " +
          mean_sd(across(g, [](auto& m) { return m.bulk_packing; }), "%.3f") + " | " +
          mean_sd(across(g, [](auto& m) { return m.mean_load; }), "%.1f") + " | " +
          mean_sd(across(g, [](auto& m) { return m.peak_load; }), "%.1f") + " | " +
          mean_sd(across(g, [](auto& m) { return m.final_q; }), "%.1f", 1e-3) + " | " +
          mean_sd(across(g, [](auto& m) { return m.final_volumetric; }), "%.4f") + " | " +
          mean_sd(across(g, [](auto& m) { return m.worst_confinement; }), "%+.1f") + " |\n";
  }

  // Table 2 across the seeds: the mono pair from two specimens' seed means, a layered specimen
  // from each seed's own difference (its two sizes share a realisation).
  md += "\nTable 2 across the realisations, mean " + E +
        " (small - large), mean ± standard error across the seeds (n: seeds):\n\n| assembly | n | small | "
        "large | difference | the seeds' differences |\n|---|---|---|---|---|---|\n";
  std::map<std::string, finding_row> strain_contrast;  // layered specimen -> its difference
  auto se_text = [](const analysis::sample_summary& s) { return mean_se(s.mean, s.standard_error); };
  const specimen_group *mono3 = find_group(groups, "mono3"), *mono5 = find_group(groups, "mono5");
  if (mono3 && mono5 && !mono3->layered && !mono5->layered) {
    const auto s = across(*mono3, [](auto& m) { return m.small_strain; });
    const auto l = across(*mono5, [](auto& m) { return m.large_strain; });
    const auto d = analysis::difference(s, l);
    md += format("| mono3 / mono5 | %zu, %zu | ", s.count, l.count) + se_text(s) + " | " + se_text(l) +
          " | " + mean_se(d.value, d.standard_error) + " | (two specimens) |\n";
  }
  for (const auto& g : groups) {
    if (!g.layered) continue;
    std::vector<real> diffs;
    std::string listed;
    for (const auto& m : g.seeds) {
      diffs.push_back(m.small_strain - m.large_strain);
      if (!std::isnan(diffs.back())) listed += (listed.empty() ? "" : ", ") + format("%+.4f", diffs.back());
    }
    const auto d = analysis::summarise(diffs);
    md += format("| %s | %zu | ", g.specimen.c_str(), d.count) +
          se_text(across(g, [](auto& m) { return m.small_strain; })) + " | " +
          se_text(across(g, [](auto& m) { return m.large_strain; })) + " | " + se_text(d) + " | " + listed +
          " |\n";
    strain_contrast[g.specimen] = {"", "", d.mean, d.standard_error, 1, "", d.count == 0 ? 0 : d.count - 1};
  }

  // The paper's findings (§4), each as a measure the paper's sign makes positive.
  std::vector<finding_row> findings;
  const auto load = [](const specimen_group* g) {
    return g ? across(*g, [](auto& m) { return m.mean_load; }) : analysis::sample_summary{};
  };
  if (mono3 && mono5)
    findings.push_back(between("The 3 mm specimen carries more load than the 5 mm one (Fig. 8)",
                               "deviatoric load over the stroke, mono3 - mono5", load(mono3), load(mono5), 1,
                               " N"));
  for (const auto& g : groups) {
    if (!g.layered || !mono3 || !mono5) continue;
    // Closer to mono5 than to mono3: the distance past the two monos' midpoint, towards mono5.
    const auto p3 = load(mono3), p5 = load(mono5), ps = load(&g);
    const real towards_5 = p5.mean < p3.mean ? -1 : 1;
    analysis::sample_summary mid;
    mid.count = std::min(p3.count, p5.count);
    mid.mean = 0.5 * (p3.mean + p5.mean);
    mid.standard_error = 0.5 * std::hypot(p3.standard_error, p5.standard_error);
    finding_row f =
        between("The segregated specimens respond close to the 5 mm one (Fig. 8)",
                "load over the stroke of " + g.specimen + " past the monos' midpoint, towards mono5", ps, mid,
                1, " N");
    f.value *= towards_5;
    findings.push_back(f);
  }
  for (const auto& [name, d] : strain_contrast) {
    finding_row f = d;
    f.finding = "The small grains take the larger shear strain (Table 2)";
    f.measure = "mean " + E + " small - large, " + name;
    findings.push_back(f);
  }
  const char* const by_size[] = {"seg4-3", "seg4.5-3", "seg5-3"};
  for (int k = 0; k + 1 < 3; ++k) {
    const auto a = strain_contrast.find(by_size[k]), b = strain_contrast.find(by_size[k + 1]);
    if (a == strain_contrast.end() || b == strain_contrast.end()) continue;
    findings.push_back({"The contrast falls as the coarse size grows (Table 2)",
                        "difference of " + a->first + " - that of " + b->first,
                        a->second.value - b->second.value,
                        std::hypot(a->second.standard_error, b->second.standard_error), 1, "",
                        std::min(a->second.dof, b->second.dof)});
  }
  for (const auto& g : groups) {
    if (!g.layered) continue;
    const auto b = across(g, [](auto& m) { return m.bulge_contrast; });
    findings.push_back({"The specimen bulges in its 3 mm half (Fig. 2)",
                        "membrane's radial displacement, fine half - coarse half, " + g.specimen, b.mean,
                        b.standard_error, 1e3, " mm", b.count == 0 ? 0 : b.count - 1});
  }
  md += "\nThe paper's findings, each as a measure that its sign makes positive; mean across the seeds ± "
        "standard "
        "error, t = mean / standard error, reproduced when t exceeds Student's two-sided 95 % value for the "
        "seeds' "
        "degrees of freedom (4.30 for three seeds; for two specimens the smaller count less one):\n\n| "
        "finding | "
        "measure | mean ± SE | t | verdict |\n|---|---|---|---|---|\n";
  std::string findings_csv = "finding,measure,mean,standard_error,dof,t,t_95,verdict\n";
  for (const auto& f : findings) {
    const real t = f.value / f.standard_error;
    const bool has_se = f.dof > 0 && f.standard_error > 0;
    md += "| " + f.finding + " | " + f.measure + " | " +
          (has_se ? format("%+.4g ± %.2g%s", f.scale * f.value, f.scale * f.standard_error, f.unit)
                  : format("%+.4g%s", f.scale * f.value, f.unit)) +
          " | " + (has_se ? format("%+.1f", t) : std::string("–")) + " | " + verdict(f) + " |\n";
    findings_csv += "\"" + f.finding + "\",\"" + f.measure + "\",";
    for (const real v : {f.value, f.standard_error}) {
      if (!std::isnan(v)) append_real(findings_csv, v);
      findings_csv += ',';
    }
    findings_csv += std::to_string(f.dof) + ',';
    if (has_se) append_real(findings_csv, t);
    findings_csv += ',';
    if (f.dof > 0) append_real(findings_csv, analysis::student_t_95(f.dof));
    std::string v = verdict(f);
    v.erase(std::remove(v.begin(), v.end(), '*'), v.end());
    findings_csv += ",\"" + v + "\"\n";
  }
  write_text_file((out_dir / "realisations.md").string(), "# " + md.substr(3));
  write_text_file((out_dir / "realisations.csv").string(), csv);
  write_text_file((out_dir / "findings.csv").string(), findings_csv);
  out << "realisations (" << groups.size() << " specimens, up to " << most << " seeds) and "
      << findings.size() << " findings written to " << (out_dir / "realisations.md").string() << "\n";
  return md;
}

}  // namespace granulartriax::tool
