// SPDX-License-Identifier: MIT
// What `granulartriax study` aggregates: study_results.hpp.
#include "study_results.hpp"

#include "provenance.hpp"
#include "realisations.hpp"
#include "study_file.hpp"
#include "tool_support.hpp"

#include <granulartriax/analysis/sample_statistics.hpp>
#include <granulartriax/analysis/strength_envelope.hpp>
#include <granulartriax/io/detail/csv_table.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>

namespace granulartriax::tool {
namespace {

namespace fs = std::filesystem;
constexpr real nan = std::numeric_limits<real>::quiet_NaN();
constexpr real degree = std::numbers::pi / 180;

/// The shear rows of a run's record.csv.
analysis::shear_curve read_shear_curve(const fs::path& record) {
  io::detail::csv_table t(record.string(),
                          "stage,axial_strain,deviatoric_stress,volumetric_strain,applied_pressure");
  const std::size_t stage = t.require("stage"), strain = t.require("axial_strain"),
                    q = t.require("deviatoric_stress"), volume = t.require("volumetric_strain"),
                    pressure = t.require("applied_pressure");
  analysis::shear_curve c;
  while (t.next()) {
    if (t.field(stage) != "shear") continue;
    c.axial_strain.push_back(t.real_at(strain));
    c.deviatoric_stress.push_back(t.real_at(q));
    c.volumetric_strain.push_back(t.real_at(volume));
    c.confining_stress.push_back(t.real_at(pressure));
  }
  return c;
}

/// A run and what its curve gave.
struct measured_run {
  const study_run* run = nullptr;
  analysis::shear_measures m;
};

/// The envelopes of one specimen and seed over its pressures.
struct seed_envelope {
  std::uint64_t seed = 1;
  std::size_t pressures = 0;
  analysis::mohr_coulomb peak, end;
  std::string why;  ///< why there is none
};

/// The fit over `circles`, or NaN with the reason when they cannot make one.
analysis::mohr_coulomb fit_or_why(const std::vector<analysis::mohr_circle>& circles, std::string& why) {
  try {
    auto f = analysis::fit_mohr_coulomb(circles);
    if (std::isnan(f.friction_angle)) why = "the circles' tops rise at a slope of 1 or more";
    return f;
  } catch (const std::exception& e) {
    why = e.what();
    return {};
  }
}

void csv_real(std::string& csv, real v) {
  csv += ',';
  if (std::isfinite(v)) append_real(csv, v);
}

/// A last CSV field of free text: its commas made semicolons.
void csv_notes(std::string& csv, std::string notes) {
  std::replace(notes.begin(), notes.end(), ',', ';');
  csv += "," + notes + "\n";
}

}  // namespace

std::string write_study_results(const std::vector<study_run>& runs, const std::string& out_dir,
                                const std::string& settings) {
  // Per run.
  std::vector<measured_run> measured;
  std::string strength =
      "run,specimen,seed,confining_pressure,sigma_3_at_peak,peak_deviatoric_stress,axial_strain_at_peak,"
      "secant_modulus_50,dilatancy_rate_at_peak,dilatancy_angle_at_peak_deg,sigma_3_at_end,"
      "end_deviatoric_stress,dilatancy_rate_at_end,notes\n";
  for (const auto& r : runs) {
    measured_run mr{&r, analysis::shear_measures_of(read_shear_curve(fs::path(r.folder) / "record.csv"))};
    const auto& m = mr.m;
    strength += r.name + "," + r.specimen + "," + std::to_string(r.seed);
    csv_real(strength, r.pressure);
    csv_real(strength, m.confining_stress_at_peak);
    csv_real(strength, m.peak_deviatoric_stress);
    csv_real(strength, m.axial_strain_at_peak);
    csv_real(strength, m.secant_modulus_50);
    csv_real(strength, m.dilatancy_rate_at_peak);
    csv_real(strength, m.dilatancy_angle_at_peak / degree);
    csv_real(strength, m.confining_stress_at_end);
    csv_real(strength, m.end_deviatoric_stress);
    csv_real(strength, m.dilatancy_rate_at_end);
    csv_notes(strength, m.why);
    measured.push_back(std::move(mr));
  }
  // Per specimen (in the study's order) and seed: the envelopes over the pressures.
  std::vector<std::string> specimens;
  for (const auto& r : runs)
    if (std::find(specimens.begin(), specimens.end(), r.specimen) == specimens.end())
      specimens.push_back(r.specimen);
  std::string envelope =
      "specimen,seed,pressures,friction_angle_peak_deg,cohesion_peak,residual_peak,friction_angle_end_deg,"
      "cohesion_end,residual_end,notes\n";
  std::string md = "# Study\n\n" + settings + "\n\n";
  std::string table = "| specimen | sigma_3 [kPa] | seeds | q peak [kPa] | axial strain at peak | E50 [MPa] "
                      "| psi at peak [deg] | "
                      "q end [kPa] | d eps_v / d eps_a at end |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string envelopes =
      "| specimen | seeds | pressures | phi peak [deg] | c peak [kPa] | phi end [deg] | c end [kPa] |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const auto& specimen : specimens) {
    std::map<real, std::vector<const measured_run*>> by_pressure;
    std::map<std::uint64_t, std::vector<const measured_run*>> by_seed;
    for (const auto& mr : measured)
      if (mr.run->specimen == specimen) {
        by_pressure[mr.run->pressure].push_back(&mr);
        by_seed[mr.run->seed].push_back(&mr);
      }
    for (const auto& [pressure, group] : by_pressure) {
      const auto across = [&](auto get) {
        std::vector<real> v;
        for (const auto* mr : group) v.push_back(get(mr->m));
        return analysis::summarise(v);
      };
      table += "| " + specimen + " | " + format("%g", 1e-3 * pressure) + " | " +
               std::to_string(group.size()) + " | " +
               mean_sd(across([](auto& m) { return m.peak_deviatoric_stress; }), "%.1f", 1e-3) + " | " +
               mean_sd(across([](auto& m) { return m.axial_strain_at_peak; }), "%.4f") + " | " +
               mean_sd(across([](auto& m) { return m.secant_modulus_50; }), "%.2f", 1e-6) + " | " +
               mean_sd(across([](auto& m) { return m.dilatancy_angle_at_peak; }), "%.1f", 1 / degree) +
               " | " + mean_sd(across([](auto& m) { return m.end_deviatoric_stress; }), "%.1f", 1e-3) +
               " | " + mean_sd(across([](auto& m) { return m.dilatancy_rate_at_end; }), "%.3f") + " |\n";
    }
    std::vector<seed_envelope> fits;
    for (const auto& [seed, group] : by_seed) {
      seed_envelope f;
      f.seed = seed;
      f.pressures = group.size();
      std::vector<analysis::mohr_circle> peak, end;
      for (const auto* mr : group) {
        const auto& m = mr->m;
        if (std::isfinite(m.peak_deviatoric_stress))
          peak.push_back({m.confining_stress_at_peak, m.confining_stress_at_peak + m.peak_deviatoric_stress});
        if (std::isfinite(m.end_deviatoric_stress))
          end.push_back({m.confining_stress_at_end, m.confining_stress_at_end + m.end_deviatoric_stress});
      }
      std::string why_peak, why_end;
      f.peak = fit_or_why(peak, why_peak);
      f.end = fit_or_why(end, why_end);
      if (!why_peak.empty()) f.why = "peak: " + why_peak;
      if (!why_end.empty()) f.why += (f.why.empty() ? "" : "; ") + std::string("end: ") + why_end;
      envelope += specimen + "," + std::to_string(seed) + "," + std::to_string(f.pressures);
      csv_real(envelope, f.peak.friction_angle / degree);
      csv_real(envelope, f.peak.cohesion);
      csv_real(envelope, f.peak.residual);
      csv_real(envelope, f.end.friction_angle / degree);
      csv_real(envelope, f.end.cohesion);
      csv_real(envelope, f.end.residual);
      csv_notes(envelope, f.why);
      fits.push_back(f);
    }
    const auto across_seeds = [&](auto get) {
      std::vector<real> v;
      for (const auto& f : fits) v.push_back(get(f));
      return analysis::summarise(v);  // NaN entries (no envelope) left out
    };
    const auto phi_peak = across_seeds([](auto&f) { return f.peak.friction_angle; }),
               c_peak = across_seeds([](auto&f) { return f.peak.cohesion; }),
               phi_end = across_seeds([](auto&f) { return f.end.friction_angle; }),
               c_end = across_seeds([](auto&f) { return f.end.cohesion; });
    // The mean across the seeds, and its 95 % confidence half-width (Student's t times the SE);
    // the residual columns stay empty.
    const auto summary_row = [&](const char* what, auto get) {
      envelope += specimen + "," + what + "," + std::to_string(by_pressure.size());
      csv_real(envelope, get(phi_peak) / degree);
      csv_real(envelope, get(c_peak));
      csv_real(envelope, nan);
      csv_real(envelope, get(phi_end) / degree);
      csv_real(envelope, get(c_end));
      csv_real(envelope, nan);
      envelope += ",\n";
    };
    summary_row("mean", [](const analysis::sample_summary& s) { return s.mean; });
    summary_row("ci95", [](const analysis::sample_summary& s) {
      return s.count >= 2 ? analysis::student_t_95(s.count - 1) * s.standard_error : nan;
    });
    envelopes += "| " + specimen + " | " + std::to_string(phi_peak.count) + " | " +
                 std::to_string(by_pressure.size()) + " | " + mean_ci95(phi_peak, "%.1f", 1 / degree) +
                 " | " + mean_ci95(c_peak, "%.1f", 1e-3) + " | " + mean_ci95(phi_end, "%.1f", 1 / degree) +
                 " | " + mean_ci95(c_end, "%.1f", 1e-3) + " |\n";
  }
  md +=
      "## Per confining pressure\n\nMean ± standard deviation across the seeds.\n\n" + table +
      "\n## Mohr–Coulomb envelopes\n\nPer seed, the least-squares envelope of its circles over the pressures "
      "(s-t fit); here their mean ± the 95 % confidence half-width across the seeds (Student's t times "
      "the standard error; one seed: no interval). Peak: the circles at the peak deviatoric stress; end: "
      "at the mean deviatoric stress over the last tenth of the axial strain, a critical state only where "
      "the volume has stopped changing there (the last column above near 0).\n\n" +
      envelopes +
      "\nDefinitions: E50 is q_peak / 2 over the axial strain where q first reaches it; psi is the dilatancy "
      "angle, sin psi = r / (r - 2) with r = d eps_v / d eps_a (contraction positive) fitted over 2 % of "
      "axial strain around the peak. Per run: strength.csv; per seed: envelope.csv.\n";
  fs::create_directories(out_dir);
  write_text_file((fs::path(out_dir) / "strength.csv").string(), strength);
  write_text_file((fs::path(out_dir) / "envelope.csv").string(), envelope);
  write_text_file((fs::path(out_dir) / "study.md").string(), md);
  return md;
}

}  // namespace granulartriax::tool
