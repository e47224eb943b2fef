// SPDX-License-Identifier: MIT
// `granulartriax study STUDY.toml`: specimens x confining pressures x seeds as runs, in parallel on
// this machine, each resumable in its own folder; then their strength measures, Mohr–Coulomb
// envelopes with confidence intervals from the seeds, and figures.
#include "config_reader.hpp"
#include "figure_scripts.hpp"
#include "provenance.hpp"
#include "run_queue.hpp"
#include "study_file.hpp"
#include "study_results.hpp"
#include "tool_support.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace granulartriax::tool {
namespace {

namespace fs = std::filesystem;

struct study_options {
  std::string file, output, python, scripts;
  int jobs = 0;
  bool overwrite = false, no_figures = false;
  double checkpoint_minutes = 30;
  std::size_t checkpoint_steps = 0;
};

/// "a, b and c".
std::string listing(const std::vector<std::string>& items) {
  std::string t;
  for (std::size_t k = 0; k < items.size(); ++k)
    t += (k == 0 ? "" : k + 1 == items.size() ? " and " : ", ") + items[k];
  return t;
}

/// The paragraph of study.md on what ran.
std::string settings_paragraph(const study_plan& p, std::size_t runs) {
  std::vector<std::string> pressures, seeds;
  for (const real v : p.pressures) pressures.push_back(format("%g", 1e-3 * v));
  for (const auto s : p.seeds) seeds.push_back(std::to_string(s));
  std::string t = format("%zu runs of `granulartriax study %s` at commit %s: specimens ", runs,
                         p.file.c_str(), source_commit()) +
                  listing(p.specimens) + " at confining pressures of " + listing(pressures) + " kPa, seeds " +
                  listing(seeds) + "; preset size " + p.size;
  if (!p.config_path.empty()) t += ", config " + p.config_path;
  if (!p.set.empty()) {
    std::vector<std::string> quoted;
    for (const auto& s : p.set) quoted.push_back("`" + s + "`");
    t += ", set " + listing(quoted);
  }
  return t + format("; %d thread%s per run.", p.threads, p.threads == 1 ? "" : "s");
}

void run_study(const study_options& o, std::ostream& out) {
  study_plan p = read_study_file(o.file);
  if (!o.output.empty()) p.output = o.output;
  // The runs seed by seed, so that an interrupted study has whole sets of realisations; within
  // a seed specimen by specimen, each over its pressures.
  std::vector<queued_run> queue;
  std::vector<study_run> runs;
  for (const auto seed : p.seeds)
    for (const auto& specimen : p.specimens)
      for (const real pressure : p.pressures) {
        queued_run q;
        q.invocation.specimen = specimen;
        q.invocation.size = p.size;
        q.invocation.config_path = p.config_path;
        q.invocation.config_text = p.config_text;
        q.invocation.threads = p.threads;
        q.invocation.overrides = p.set;
        q.invocation.overrides.push_back(format("confine.pressure=%.17g", pressure));
        if (const auto set = seed_override(seed)) q.invocation.overrides.push_back(*set);
        q.config = config_of(q.invocation);
        q.config.test.label = study_run_name(specimen, pressure, seed);
        q.config.test.output_dir = (fs::path(p.output) / q.config.test.label).string();
        q.name = q.config.test.label;
        q.alone = "--overwrite starts every run of the study anew; or remove " + q.config.test.output_dir;
        q.rerun = "granulartriax study " + o.file + (o.output.empty() ? "" : " --output " + o.output);
        runs.push_back({q.config.test.label, specimen, pressure, seed, q.config.test.output_dir});
        queue.push_back(std::move(q));
      }
  queue_options q;
  q.output = p.output;
  q.who = "this study";
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  q.jobs = o.jobs > 0 ? o.jobs : p.jobs > 0 ? p.jobs : std::max(1, cores / p.threads);
  q.overwrite = o.overwrite;
  q.checkpoint_minutes = o.checkpoint_minutes;
  q.checkpoint_steps = o.checkpoint_steps;
  run_queue(queue, q, out);
  const std::string md = write_study_results(runs, p.output, settings_paragraph(p, runs.size()));
  out << md.substr(md.find("## Mohr"));
  out << "strength.csv, envelope.csv and study.md in " << p.output << "\n";
  if (o.no_figures) return;
  const fs::path scripts = scripts_folder(o.scripts, {"plot_study.py", "figure_support.py"});
  require_matplotlib(o.python, "The study's tables are written");
  out.flush();
  const std::vector<std::string> argv{o.python, (scripts / "plot_study.py").string(), p.output};
  if (const int st = run_program(argv); st != 0)
    throw config_error(o.python + " " + argv[1] + " failed with exit status " + std::to_string(st) +
                       "; the tables are written, the figures are not complete");
}

}  // namespace

command add_study_command(CLI::App& parent) {
  auto o = std::make_shared<study_options>();
  o->python = default_python();
  CLI::App* app = parent.add_subcommand(
      "study", "Run a study (specimens x confining pressures x seeds) and fit its Mohr-Coulomb envelopes");
  app->add_option("study", o->file, "Study file (TOML): see docs/command-line.md, \"granulartriax study\"")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--output", o->output, "The study's folder (overrides the study file's `output`)");
  app->add_option("--jobs", o->jobs, "Runs at once (overrides the study file's `jobs`)")
      ->check(CLI::Range(1, 64));
  app->add_flag("--overwrite", o->overwrite,
                "Start every run anew, clearing its folder (without it a run resumes from its checkpoint, a "
                "finished one is not run again, and a folder of another run is refused)");
  add_checkpoint_options(app, o->checkpoint_minutes, o->checkpoint_steps);
  app->add_option("--python", o->python, "Python 3 with matplotlib, for the figures")->capture_default_str();
  app->add_option("--scripts", o->scripts,
                  "Folder of plot_study.py (default: $GRANULARTRIAX_SCRIPTS, the installed "
                  "share/granulartriax/scripts, the source tree)");
  app->add_flag("--no-figures", o->no_figures, "Write the tables only");
  app->footer(
      "Every run is a `granulartriax run` in FOLDER/SPECIMEN-PkPa (seed 1) or FOLDER/SPECIMEN-PkPa-seedK, "
      "resumable alone with `run --resume`; the same study command again goes on where it stopped. "
      "Then strength.csv (per run: peak and end deviatoric stress, E50, dilatancy), envelope.csv (per "
      "specimen and seed: the Mohr-Coulomb envelope at the peak and at the end of the stroke; their mean and "
      "95 % confidence half-width across the seeds), study.md, and with python3 and matplotlib "
      "mohr_circles.png, stress_paths.png and volumetric_paths.png. `granulartriax report FOLDER` adds the "
      "confinement validation and the strain of every run.");
  return {app, [o](std::ostream& out) { run_study(*o, out); }};
}

}  // namespace granulartriax::tool
