// SPDX-License-Identifier: MIT
// `granulartriax report`: the paper's analyses of finished triaxial tests (confinement validation
// at every snapshot, §3.4; per-particle Green strain over the stroke, §4.2; Table 2) and their
// figures (load-stroke, confinement pressure against stroke, E_zx histograms and slices).
#include "analysis_commands.hpp"
#include "figure_scripts.hpp"
#include "output_folder.hpp"
#include "realisations.hpp"
#include "results_markdown.hpp"
#include "table_2.hpp"

#include <granulartriax/analysis/sample_statistics.hpp>
#include <granulartriax/io/detail/csv_table.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace granulartriax::tool {

namespace {

namespace fs = std::filesystem;

struct report_options {
  std::string folder, output;
  std::int32_t membrane_species = 100;  // what `granulartriax run` writes
  real target_pressure = 0;
  CLI::Option* target_option = nullptr;
  std::size_t theta_bins = 24, z_bins = 12;
  real max_aspect_ratio = 5;
  std::string estimator = "element-average";
  std::string component = "zx";
  std::string python, scripts;
  bool no_figures = false;
};

// The paper's five specimens (granulartriax paper's names), in the order of its figures.
const std::vector<std::string> paper_order{"mono3", "mono5", "seg4-3", "seg4.5-3", "seg5-3"};

/// One snapshot of a test: its stroke [mm] and the stem "stroke_02.50mm".
struct snapshot_file {
  real stroke_mm = 0;
  std::string stem;
};

/// A test folder and what the report found in it.
struct test_result {
  std::string name;  ///< folder name
  fs::path folder;
  std::vector<snapshot_file> snapshots;
  real target_pressure = 0;  ///< [Pa]
  std::optional<strain_outcome> strain;
  std::vector<std::pair<real, real>> confinement;  ///< (stroke [mm], deviation [%]) per snapshot
};

/// Why a test folder is no result: its run_summary.toml says it stopped after an earlier stage
/// than the shear (`run --until`), or it has no run_summary.toml but the invocation a run starts
/// with or checkpoints (a run still going, or stopped by a signal or a fault: its folder is not
/// ours to write in); "" for a whole test or a folder of an earlier tool (neither).
std::string why_unfinished(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(folder / "run_summary.toml", ec) &&
      (fs::exists(folder / invocation_file_name, ec) ||
       (fs::is_directory(folder / "checkpoints", ec) && !fs::is_empty(folder / "checkpoints", ec))))
    return "the run is not finished (no run_summary.toml: still running, or stopped)";
  std::ifstream in(folder / "run_summary.toml");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("last_stage = \"", 0) == 0) {
      const std::string stage = line.substr(14, line.find('"', 14) - 14);
      return stage == "shear" ? std::string() : "the test stopped after " + stage + " (run --until)";
    }
  return {};
}

/// The test folders of `dir`: itself when it holds record.csv, else its sub-folders that do, the
/// paper's specimens first and in its order. An unfinished test (why_unfinished) is no result:
/// refused when it is `dir`, left out with a line on `out` when it is a sub-folder.
std::vector<fs::path> test_folders(const fs::path& dir, std::ostream& out) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw io_error(dir.string(), 0, "", "not a folder");
  if (fs::is_regular_file(dir / "record.csv", ec)) {
    if (const auto why = why_unfinished(dir); !why.empty())
      throw io_error(dir.string(), 0, "",
                     why + ": `granulartriax run --resume " + dir.string() + "` takes it to the end");
    return {dir};
  }
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory() || !fs::is_regular_file(e.path() / "record.csv", ec)) continue;
    if (const auto why = why_unfinished(e.path()); !why.empty()) {
      out << e.path().string() << ": left out, " << why << "\n";
      continue;
    }
    found.push_back(e.path());
  }
  if (ec) throw io_error(dir.string(), 0, "", "cannot list the folder: " + ec.message());
  // Seed by seed (`paper --seeds`), each seed's specimens in the paper's order.
  auto rank = [](const fs::path& p) {
    const auto [specimen, seed] = parse_realisation_name(p.filename().string());
    const auto it = std::find(paper_order.begin(), paper_order.end(), specimen);
    return std::make_tuple(seed, static_cast<std::size_t>(it - paper_order.begin()), p.filename().string());
  };
  std::sort(found.begin(), found.end(),
            [&](const fs::path& a, const fs::path& b) { return rank(a) < rank(b); });
  if (found.empty())
    throw io_error(
        dir.string(), 0, "",
        "no record.csv in the folder or in its sub-folders: give a folder written by granulartriax run or "
        "granulartriax paper");
  return found;
}

/// The particle snapshots particles_stroke_SS.SSmm.csv of `folder`, by increasing stroke.
std::vector<snapshot_file> snapshots_of(const fs::path& folder) {
  static const std::regex pattern(R"(particles_(stroke_([0-9]+\.[0-9]+)mm)\.csv)");
  std::vector<snapshot_file> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, pattern)) out.push_back({std::stod(m[2].str()), m[1].str()});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.stroke_mm < b.stroke_mm; });
  return out;
}

/// One row of membrane_balance.csv (written by the run at each snapshot) [N].
struct balance_row {
  real contact_outward = 0, confinement_inward = 0, bond_inward = 0, self_contact_inward = 0, residual = 0,
       ring_contact_outward = 0;
};

/// membrane_balance.csv of a test folder, by stroke [mm]; empty when the run did not write it.
std::map<real, balance_row> balance_of(const fs::path& folder) {
  std::map<real, balance_row> out;
  std::error_code ec;
  const fs::path path = folder / "membrane_balance.csv";
  if (!fs::is_regular_file(path, ec)) return out;
  io::detail::csv_table t(path.string(), "stroke_mm,time,contact_outward,confinement_inward,bond_inward,...");
  const std::size_t c[] = {t.require("stroke_mm"),           t.require("contact_outward"),
                           t.require("confinement_inward"),  t.require("bond_inward"),
                           t.require("self_contact_inward"), t.require("residual"),
                           t.require("ring_contact_outward")};
  while (t.next())
    out[t.real_at(c[0])] = {t.real_at(c[1]), t.real_at(c[2]), t.real_at(c[3]),
                            t.real_at(c[4]), t.real_at(c[5]), t.real_at(c[6])};
  return out;
}

/// The row of `rows` at `stroke_mm` (the snapshot names round to 0.01 mm), or null.
const balance_row* balance_at(const std::map<real, balance_row>& rows, real stroke_mm) {
  for (const auto& [s, r] : rows)
    if (std::abs(s - stroke_mm) < 0.006) return &r;
  return nullptr;
}

/// The confinement pressure asked for in `record.csv`: its applied_pressure in the last row [Pa].
real target_pressure_of(const fs::path& record) {
  io::detail::csv_table t(record.string(), "time,stage,...,applied_pressure,...");
  const std::size_t c = t.require("applied_pressure");
  std::optional<real> last;
  while (t.next()) last = t.real_at(c);
  if (!last || !(*last > 0))
    throw io_error(record.string(), t.line(), "applied_pressure", "no row with a positive applied pressure");
  return *last;
}

void draw_figures(const report_options& o, const fs::path& data_dir, const fs::path& out_dir,
                  std::ostream& out) {
  const fs::path scripts = scripts_folder(o.scripts, {"plot_triaxial.py", "plot_strain.py"});
  const std::string python = o.python;
  require_matplotlib(python, "The analyses above are written");
  out.flush();
  for (const char* script : {"plot_triaxial.py", "plot_strain.py"}) {
    const std::vector<std::string> argv{
        python,     (scripts / script).string(), data_dir.string(), "--out", out_dir.string(), "--component",
        o.component};
    if (const int st = run_program(argv); st != 0)
      throw config_error(python + " " + (scripts / script).string() + " failed with exit status " +
                         std::to_string(st) + "; the analyses are written, the figures are not complete");
  }
}

/// "K of N tests could not be reported: NAME: why; ...".
std::string failure_list(const std::vector<std::pair<std::string, std::string>>& failed, std::size_t of) {
  std::string m = format("%zu of the %zu tests could not be reported", failed.size(), of);
  for (std::size_t k = 0; k < failed.size(); ++k)
    m += (k == 0 ? ": " : "; ") + failed[k].first + ": " + failed[k].second;
  return m;
}

void analyse_test(const report_options& o, test_result& t, std::ostream& out);

void run_report(const report_options& o, std::ostream& out) {
  const fs::path dir = o.folder;
  const auto folders = test_folders(dir, out);
  const fs::path out_dir = o.output.empty() ? dir : fs::path(o.output);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw io_error(out_dir.string(), 0, "", "cannot create the output folder: " + ec.message());

  std::vector<test_result> tests;
  // A test that cannot be analysed (a bad file) does not stop the others: it is listed at the end,
  // left out of the tables with its reason, and the report exits 1.
  std::vector<std::pair<std::string, std::string>> failed;  // (test, what was wrong)
  for (const auto& folder : folders) {
    test_result t;
    t.folder = folder;
    t.name = folder == dir ? fs::weakly_canonical(folder).filename().string() : folder.filename().string();
    try {
      analyse_test(o, t, out);
    } catch (const std::exception& e) {
      out << "  " << t.name << ": not reported: " << e.what() << "\n";
      failed.emplace_back(t.name, e.what());
      continue;
    }
    tests.push_back(std::move(t));
  }
  if (tests.empty()) {  // no page of an earlier report may pass for this one
    for (const char* name :
         {"results.md", "table2.md", "table2.csv", "realisations.md", "realisations.csv", "findings.csv"})
      fs::remove(out_dir / name, ec);
    throw config_error(failure_list(failed, folders.size()));
  }
  std::vector<specimen_outcome> outcomes;
  for (const auto& t : tests) {
    specimen_outcome& r = outcomes.emplace_back();
    r.name = t.name;
    r.folder = t.folder;
    r.confinement = t.confinement;
    if (t.strain) r.strain = t.strain->by_species;
    if (t.snapshots.size() < 2) continue;
    r.first_snapshot = t.folder / ("particles_" + t.snapshots.front().stem + ".csv");
    r.last_snapshot = t.folder / ("particles_" + t.snapshots.back().stem + ".csv");
  }
  const std::string table_2 = write_table_2(outcomes, o.component, o.estimator, out_dir, out);
  const std::string realisations =
      write_realisations(outcomes, o.membrane_species, o.component, out_dir, out);
  const bool folder_of_tests = !(folders.size() == 1 && folders.front() == dir);
  write_results_markdown(outcomes, table_2 + "\n" + realisations, failed,
                         folder_of_tests ? dir / "summary.csv" : fs::path(), out_dir / "results.md", out);
  // The figure scripts draw every test folder they find: with a test left out they would draw
  // its files of an earlier report beside the others'.
  if (!failed.empty()) {
    if (!o.no_figures) out << "figures not drawn: a test is left out\n";
    throw config_error(failure_list(failed, folders.size()));
  }
  if (!o.no_figures) draw_figures(o, dir, out_dir, out);
}

/// The pressure at every snapshot and the strain of one test folder `t.folder`, into `t` and
/// the folder's files. Throws on a bad file, naming it.
void analyse_test(const report_options& o, test_result& t, std::ostream& out) {
  const fs::path& folder = t.folder;
  std::error_code ec;
  t.snapshots = snapshots_of(folder);
  t.target_pressure =
      o.target_option->count() ? o.target_pressure : target_pressure_of(folder / "record.csv");
  const std::string log_path = (folder / "report.log").string();
  std::ofstream log(log_path, std::ios::trunc);
  if (!log) throw io_error(log_path, 0, "", "cannot open for writing");
  out << t.name << ": " << t.snapshots.size() << " snapshots, confinement "
      << format("%.6g", t.target_pressure) << " Pa (details in " << log_path << ")\n";

  // Confinement validation (paper §3.4) at every snapshot with its membrane contacts.
  std::string evolution =
      "# granulartriax report: membrane pressure reconstructed from the membrane-specimen contacts of each "
      "snapshot "
      "(docs/pressure.md)\n"
      "stroke_mm,mean_pressure,area_weighted_pressure,smooth_cylinder_pressure,min_pressure,max_pressure,"
      "target_pressure,deviation_percent,elements,contacts_in_elements,membrane_contacts,"
      "balance_contact_outward,balance_confinement_inward,balance_bond_inward,balance_self_contact_inward,"
      "balance_residual,balance_ring_contact_outward\n";
  const auto balance = balance_of(folder);
  real worst = 0;
  std::size_t done = 0;
  for (const auto& s : t.snapshots) {
    const fs::path contacts = folder / ("membrane_contacts_" + s.stem + ".csv");
    if (!fs::is_regular_file(contacts, ec)) continue;
    pressure_request r;
    r.contacts = contacts.string();
    r.snapshot = (folder / ("particles_" + s.stem + ".csv")).string();
    r.output = (folder / ("pressure_" + s.stem)).string();
    r.membrane_species = o.membrane_species;
    r.theta_bins = o.theta_bins;
    r.z_bins = o.z_bins;
    r.target_pressure = t.target_pressure;
    log << "== granulartriax pressure on " << r.contacts << "\n";
    const pressure_outcome p = run_pressure(r, log);
    const real dev = 100 * (p.mesh.mean_pressure - t.target_pressure) / t.target_pressure;
    if (std::abs(dev) > std::abs(worst)) worst = dev;
    t.confinement.emplace_back(s.stroke_mm, dev);
    append_real(evolution, s.stroke_mm);
    for (const real v : {p.mesh.mean_pressure, p.mesh.area_weighted_pressure, p.mesh.smooth_cylinder_pressure,
                         p.min_pressure, p.max_pressure, t.target_pressure, dev}) {
      evolution += ',';
      append_real(evolution, v);
    }
    evolution += ',' + std::to_string(p.mesh.num_elements()) + ',' +
                 std::to_string(p.mesh.contacts_in_elements) + ',' + std::to_string(p.membrane_contacts);
    const balance_row* b = balance_at(balance, s.stroke_mm);
    for (const real v :
         {b ? b->contact_outward : 0, b ? b->confinement_inward : 0, b ? b->bond_inward : 0,
          b ? b->self_contact_inward : 0, b ? b->residual : 0, b ? b->ring_contact_outward : 0}) {
      evolution += ',';
      if (b) append_real(evolution, v);
    }
    evolution += '\n';
    out << format("  stroke %6.2f mm: membrane pressure %9.6g Pa (%+.2f %% of the target)", s.stroke_mm,
                  p.mesh.mean_pressure, dev);
    if (b)
      out << format(
          "\n      free membrane [N]: grains push out %.4g = confinement %.4g + bonds %.4g + own contacts "
          "%.4g (residual %+.2g); grains on the clamped rings %.4g",
          b->contact_outward, b->confinement_inward, b->bond_inward, b->self_contact_inward, b->residual,
          b->ring_contact_outward);
    out << "\n";
    ++done;
  }
  if (done > 0) {
    write_text_file((folder / "pressure_evolution.csv").string(), evolution);
    out << format(
        "  confinement validation: %zu snapshots, largest deviation %+.2f %% (the paper: within 5 %%)\n",
        done, worst);
  } else {
    out << "  no membrane_contacts_stroke_*.csv: no confinement validation\n";
  }

  // Per-particle Green strain (§4.2) from the start of shearing to the last snapshot.
  if (t.snapshots.size() >= 2) {
    strain_request r;
    r.reference = (folder / ("particles_" + t.snapshots.front().stem + ".csv")).string();
    r.current = (folder / ("particles_" + t.snapshots.back().stem + ".csv")).string();
    r.output = (folder / "strain.csv").string();
    r.exclude_species = {o.membrane_species};
    r.max_aspect_ratio = o.max_aspect_ratio;
    r.estimator = o.estimator;
    r.component = o.component;
    r.histogram = (folder / ("strain_" + o.component + "_histogram.csv")).string();
    r.slice = (folder / ("strain_" + o.component + "_slice.csv")).string();
    log << "== granulartriax strain " << r.reference << " -> " << r.current << "\n";
    t.strain = run_strain(r, log);
    out << format("  strain from %.2f to %.2f mm: %zu grains, %zu without an estimate; mean |E_%s|",
                  t.snapshots.front().stroke_mm, t.snapshots.back().stroke_mm, t.strain->particles,
                  t.strain->flagged, o.component.c_str());
    for (const auto& s : t.strain->by_species)
      out << format(" %s %.4f", diameter_mm(s).c_str(), s.magnitudes.mean);
    out << "\n";
  } else {
    out << "  fewer than two snapshots: no strain\n";
  }
  log.close();
  if (!log) throw io_error(log_path, 0, "", "write failed (disk full?)");
}

}  // namespace

command add_report_command(CLI::App& parent) {
  auto o = std::make_shared<report_options>();
  o->python = default_python();
  CLI::App* app = parent.add_subcommand("report", "Analyses and figures of finished triaxial tests: "
                                                  "confinement validation over the stroke, Green strain, "
                                                  "Table 2");
  app->footer(
      "FOLDER is a test folder written by `granulartriax run` (record.csv, particles_stroke_*.csv, "
      "membrane_contacts_stroke_*.csv) or a folder of them (`granulartriax paper`). For every test: the "
      "membrane "
      "pressure reconstructed at every snapshot (pressure_stroke_*.csv/.vtu, pressure_evolution.csv), the "
      "per-particle Green strain from the first to the last snapshot without the membrane (strain.csv, "
      "histogram "
      "and slice of --component), the details in report.log. Then table2.md and table2.csv (the paper's "
      "Table 2, "
      "signed and magnitudes, with the paper's values beside), and with python3 and matplotlib the figures "
      "load_response.png, confinement_pressure.png, confinement.png, volumetric_strain.png, "
      "strain_histograms.png "
      "and strain_slices.png in OUTPUT. Exit status 0 on success, 1 for a bad file, 2 for a bad command "
      "line.");
  app->add_option("folder", o->folder, "Test folder, or a folder of test folders")->required();
  app->add_option("--output", o->output, "Where the table and figures go (default: FOLDER)");
  app->add_option("--membrane-species", o->membrane_species,
                  "Species of the membrane particles in the snapshots")
      ->capture_default_str();
  o->target_option =
      app->add_option("--target-pressure", o->target_pressure,
                      "Confinement pressure to compare with [Pa] (default: record.csv's applied_pressure "
                      "at the end)");
  app->add_option("--theta-bins", o->theta_bins, "Pressure mesh: rectangles around the membrane")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  app->add_option("--z-bins", o->z_bins, "Pressure mesh: rectangles along the axis")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  app->add_option("--max-aspect-ratio", o->max_aspect_ratio, "Strain: drop tetrahedra with R/(3r) above this")
      ->check(CLI::Range(1.0, 1e300))
      ->capture_default_str();
  app->add_option("--estimator", o->estimator,
                  "Strain estimator: element-average (the paper's) or gradient-average")
      ->check(CLI::IsMember({"element-average", "gradient-average"}))
      ->capture_default_str();
  app->add_option("--component", o->component, "Strain component of the histograms, slices and Table 2")
      ->check(CLI::IsMember({"xx", "yy", "zz", "xy", "yz", "zx"}))
      ->capture_default_str();
  app->add_option("--python", o->python, "Python 3 with matplotlib, for the figures")->capture_default_str();
  app->add_option(
      "--scripts", o->scripts,
      "Folder of plot_triaxial.py and plot_strain.py (default: $GRANULARTRIAX_SCRIPTS, the installed "
      "share/granulartriax/scripts, the source tree)");
  app->add_flag("--no-figures", o->no_figures, "Write the analyses and the table only");
  return {app, [o](std::ostream& out) {
            if (o->target_option->count() && !(o->target_pressure > 0))
              throw usage_error("--target-pressure must be positive");
            run_report(*o, out);
          }};
}

}  // namespace granulartriax::tool
