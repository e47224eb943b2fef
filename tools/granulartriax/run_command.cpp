// SPDX-License-Identifier: MIT
// `granulartriax run CONFIG.toml`: one triaxial test; `granulartriax paper`: the paper's five
// specimens. A progress bar on a terminal, plain lines otherwise.
#include "checkpointing.hpp"
#include "config_reader.hpp"
#include "output_folder.hpp"
#include "progress_display.hpp"
#include "provenance.hpp"
#include "realisations.hpp"
#include "run_queue.hpp"
#include "run_test.hpp"
#include "stage_breakdown.hpp"
#include "tool_support.hpp"

#include <granulartriax/io/checkpoint_file.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granulartriax::tool {
namespace {

struct run_options {
  std::string config, specimen = "mono3", size = "paper", output, resume, until = "shear";
  bool overwrite = false;
  std::vector<std::string> overrides;
  double checkpoint_minutes = 30;
  std::size_t checkpoint_steps = 0;
};

struct paper_options {
  std::string size = "quick", output = "triaxial", until = "shear";
  std::vector<std::string> overrides;
  std::vector<std::string> only;
  std::vector<std::uint64_t> seeds{1};
  int jobs = 2;
  bool overwrite = false;
  double checkpoint_minutes = 30;
  std::size_t checkpoint_steps = 0;
};

}  // namespace

command add_run_command(CLI::App& parent) {
  auto o = std::make_shared<run_options>();
  CLI::App* app =
      parent.add_subcommand("run", "Run one triaxial test: consolidate, membrane, confine, shear");
  app->add_option("config", o->config, "Config file (TOML); keys not given keep the preset's value")
      ->check(CLI::ExistingFile);
  app->add_option("--specimen", o->specimen, "Preset: mono3, mono5, seg4-3, seg4.5-3, seg5-3")
      ->capture_default_str();
  app->add_option("--size", o->size, "Preset size: paper (its dimensions) or quick")->capture_default_str();
  app->add_option("--output", o->output, "Output folder (overrides the config's `output`)");
  auto* resume =
      app->add_option("--resume", o->resume,
                      "Continue the run whose output folder this is from its newest good checkpoint "
                      "(the config is the one the checkpoint recorded)")
          ->check(CLI::ExistingDirectory);
  add_set_option(app, o->overrides);
  resume->excludes(app->get_option("config"))
      ->excludes(app->get_option("--specimen"))
      ->excludes(app->get_option("--size"))
      ->excludes(app->get_option("--output"))
      ->excludes(app->get_option("--set"));
  app->add_flag("--overwrite", o->overwrite,
                "Clear the output folder of an earlier run's files first (without it such a folder is "
                "refused)")
      ->excludes(resume);
  add_checkpoint_options(app, o->checkpoint_minutes, o->checkpoint_steps);
  add_until_option(app, o->until);
  app->footer(config_help());
  return {app, [o](std::ostream& out) {
            checkpoint_plan plan;
            plan.minutes = o->checkpoint_minutes;
            plan.steps = o->checkpoint_steps;
            std::optional<io::good_checkpoint> found;
            std::optional<output_folder_lock> lock;
            run_config c;
            std::string default_note;  // how the label was chosen when the config gave none
            if (!o->resume.empty()) {
              lock.emplace(o->resume);  // before the checkpoints are read: no run is writing them
              const std::string dir = (std::filesystem::path(o->resume) / "checkpoints").string();
              std::vector<std::string> why;
              found = io::newest_good_checkpoint(dir, &why, same_run_as_folder(o->resume));
              if (!found) {
                std::string text = "no good checkpoint in " + dir + " to resume from";
                for (const auto& w : why) text += "\n  " + w;
                throw error(text);
              }
              plan.invocation =
                  decode_invocation(triaxial::checkpoint_note(found->payload, found->path), found->path);
              plan.resume = &*found;
              lock->claim();
              c = config_of(plan.invocation);
              c.test.output_dir = o->resume;
            } else {
              c = preset(o->specimen, o->size);
              plan.invocation.specimen = o->specimen;
              plan.invocation.size = o->size;
              plan.invocation.config_path = o->config;
              if (!o->config.empty()) {
                plan.invocation.config_text = read_config_text(o->config);
                apply_config(plan.invocation.config_text, o->config, c);
              }
              plan.invocation.overrides = o->overrides;
              apply_overrides(o->overrides, c);
              if (!o->output.empty()) c.test.output_dir = o->output;
              // No label (`label = ""`): the output folder's name, else the config file's, else
              // the preset's, recorded as a --set so that a resumed run has it too.
              if (c.test.label.empty()) {
                const auto [label, from] =
                    !c.test.output_dir.empty()
                        ? std::pair{std::filesystem::path(c.test.output_dir).filename().string(),
                                    "output folder"}
                    : !o->config.empty()
                        ? std::pair{std::filesystem::path(o->config).stem().string(), "config file"}
                        : std::pair{o->specimen, "preset"};
                if (label.empty() || label == "." || label == "..")
                  throw usage_error("no label: give `label` in the config or --set label=NAME");
                plan.invocation.overrides.push_back("label=" + detail::toml_quoted(label));
                apply_overrides({plan.invocation.overrides.back()}, c);
                if (c.test.output_dir.empty()) c.test.output_dir = label;
                default_note = format("%s: no label given: the %s's name, \"%s\"; output folder %s\n",
                                      label.c_str(), from, label.c_str(), c.test.output_dir.c_str());
              }
              if (c.test.output_dir.empty()) c.test.output_dir = c.test.label;
              try {
                check_runnable(c);
              } catch (const std::exception& e) {
                const std::string at = locate_keys(c, e.what());
                throw error((!at.empty()         ? at + ": "
                             : o->config.empty() ? std::string()
                                                 : o->config + ": ") +
                            e.what());
              }
              require_recordable(plan.invocation);
              lock.emplace(c.test.output_dir);
              lock->require_empty(o->overwrite);
              if (o->overwrite) lock->clear();
              lock->claim();
              write_folder_invocation(c.test.output_dir, plan.invocation);
            }
            install_stop_handlers();
            if (!default_note.empty()) std::fputs(default_note.c_str(), stderr);  // the run's first line
            progress_display display({c.test.label});
            const job_result r = run_test(c, display, 0, plan, *stage_of_name(o->until));
            display.finish();
            if (!r.ok && !r.timings.empty())
              out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
            if (r.interrupted) throw_interrupted({r}, o->until);
            if (!r.ok) throw error((o->config.empty() ? std::string() : o->config + ": ") + r.error);
            print_result(out, r);
            out << "files in " << c.test.output_dir << "\n";
          }};
}

command add_paper_command(CLI::App& parent) {
  auto o = std::make_shared<paper_options>();
  CLI::App* app = parent.add_subcommand(
      "paper", "Run the paper's five specimens at 100 kPa (mono3, mono5, seg4-3, seg4.5-3, seg5-3)");
  app->add_option("--size", o->size,
                  "quick (a smoke test: minutes) or paper (the paper's dimensions and Table 1, at the "
                  "converged accelerations of docs/convergence.md)")
      ->capture_default_str();
  app->add_option("--output", o->output, "Output folder; one sub-folder per specimen, and summary.csv")
      ->capture_default_str();
  app->add_option("--jobs", o->jobs, "Specimens run at once (one thread each)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--only", o->only, "Run only these specimens")->delimiter(',');
  app->add_option("--seeds", o->seeds,
                  "Realisations: the insertion seeds of every specimen (seed 1 in FOLDER/NAME, seed K in "
                  "FOLDER/NAME-seedK; `report` gives their mean and spread)")
      ->delimiter(',')
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 53))
      ->capture_default_str();
  add_checkpoint_options(app, o->checkpoint_minutes, o->checkpoint_steps);
  add_until_option(app, o->until);
  add_set_option(app, o->overrides);
  app->add_flag("--overwrite", o->overwrite,
                "Start every specimen anew, clearing its folder of an earlier run's files (without it a "
                "specimen resumes from its checkpoint, a finished one is not run again, and a folder of "
                "another run is refused)");
  return {app, [o](std::ostream& out) {
            const std::vector<std::string>& specimens = o->only.empty() ? paper_specimens() : o->only;
            for (const auto& set : o->overrides)
              if (set.rfind("specimen.seed", 0) == 0)
                throw usage_error("--set " + set + ": paper's seeds are given by --seeds");
            std::vector<std::uint64_t> seeds = o->seeds;
            std::sort(seeds.begin(), seeds.end());
            if (std::adjacent_find(seeds.begin(), seeds.end()) != seeds.end())
              throw usage_error("--seeds: a seed is given twice");
            // The runs, seed by seed: each seed's five specimens before the next seed's, so that an
            // interrupted study has whole sets of realisations.
            std::vector<queued_run> runs;
            for (const std::uint64_t seed : seeds)
              for (const auto& name : specimens) {
                queued_run run;
                run.invocation.specimen = name;
                run.invocation.size = o->size;
                run.invocation.threads = 1;
                run.invocation.overrides = o->overrides;
                if (const auto set = seed_override(seed)) run.invocation.overrides.push_back(*set);
                run.config = preset(name, o->size);
                apply_overrides(run.invocation.overrides, run.config);
                run.config.test.label = realisation_name(name, seed);
                run.config.test.output_dir =
                    (std::filesystem::path(o->output) / run.config.test.label).string();
                run.config.test.threads = 1;
                run.name = name;
                const std::string only = "paper --only " + name + " --seeds " + std::to_string(seed);
                run.alone = "this specimen alone: " + only + " --overwrite";
                run.rerun = "granulartriax " + only + " --size " + o->size + " --output " + o->output;
                for (const auto& set : o->overrides) run.rerun += " --set '" + set + "'";
                if (o->until != "shear") run.rerun += " --until " + o->until;
                runs.push_back(std::move(run));
              }
            queue_options q;
            q.output = o->output;
            q.who = "this `paper` command";
            q.jobs = o->jobs;
            q.overwrite = o->overwrite;
            q.until = o->until;
            q.checkpoint_minutes = o->checkpoint_minutes;
            q.checkpoint_steps = o->checkpoint_steps;
            run_queue(runs, q, out);
          }};
}

}  // namespace granulartriax::tool
