// SPDX-License-Identifier: MIT
// `granulartriax run CONFIG.toml`: one triaxial test; `granulartriax paper`: the paper's five
// specimens. A progress bar on a terminal, plain lines otherwise.
#include "checkpointing.hpp"
#include "config_reader.hpp"
#include "memory_check.hpp"
#include "output_folder.hpp"
#include "progress_display.hpp"
#include "protocols.hpp"
#include "provenance.hpp"
#include "realisations.hpp"
#include "stage_breakdown.hpp"
#include "tool_support.hpp"

#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace granulartriax::tool {
namespace {

using clock_type = std::chrono::steady_clock;

/// The bulk packing fraction as text: "-" where the specimen has no bulk (a mould less than 4
/// mean diameters across or a specimen less than 4 high: bulk_packing_fraction 0).
std::string bulk_text(const triaxial::triaxial_summary& s) {
  return s.bulk_packing_fraction > 0 ? format("%.3f", s.bulk_packing_fraction) : std::string("-");
}

/// What one test gave, for the summary.
struct job_result {
  std::string label;
  bool ok = false;
  bool interrupted = false;  ///< stopped by a signal, its checkpoint written
  bool not_started = false;  ///< a signal came before it began
  std::string rerun;         ///< for one not started: the command that runs it
  std::string error;
  std::string output_dir;
  triaxial::triaxial_summary summary;
  double wall_seconds = 0;
  triaxial::record_row last;
  std::vector<triaxial::stage_timing> timings;          ///< what each stage took in this process
  triaxial::stage last_stage = triaxial::stage::shear;  ///< the last stage run (`--until`)
  bool finished_earlier = false;  ///< `paper`: run_summary.toml had it done with these settings
};

/// How often checkpoints are written, and the invocation they record.
struct checkpoint_plan {
  double minutes = 30;    ///< wall time between checkpoints (0: not by time)
  std::size_t steps = 0;  ///< steps between checkpoints (0: not by steps)
  run_invocation invocation;
  const io::good_checkpoint* resume = nullptr;  ///< continue from this one
};

/// One test with the protocol `Protocol`, its stages up to `until`.
template <class Protocol>
job_result run_test_with(const run_config& c, progress_display& display, std::size_t job,
                         const checkpoint_plan& plan, triaxial::stage until) {
  job_result r;
  r.last_stage = until;
  r.label = c.test.label;
  r.output_dir = c.test.output_dir;
  const auto t0 = clock_type::now();
  try {
    const real stroke_end = c.test.stroke;
    Protocol test(c.test, [&](const triaxial::progress_info& i) { display.update(job, i, stroke_end); });
    triaxial::checkpoint_options checkpoints;
    checkpoints.every_steps = plan.steps;
    checkpoints.every_seconds = 60 * plan.minutes;
    checkpoints.note = encode(plan.invocation);
    checkpoints.stop_requested = [] { return stop_signal() != 0; };
    test.set_checkpoints(std::move(checkpoints));
    try {
      if (plan.resume) {
        for (const auto& why : plan.resume->rejected)
          display.message(r.label + ": skipped a bad checkpoint: " + why);
        test.resume(plan.resume->payload, plan.resume->path);
        // The bad ones are moved aside: kept for inspection, out of the way of the next checkpoints.
        for (const auto& bad : plan.resume->rejected_paths) {
          std::error_code ec;
          std::filesystem::rename(bad, bad + ".rejected", ec);
          if (!ec) display.message(r.label + ": renamed it " + bad + ".rejected");
        }
        if (until < test.current_stage() && test.current_stage() != triaxial::stage::done)
          throw usage_error(format("--until %s: the checkpoint %s is already past it, in stage %s",
                                   triaxial::stage_name(until), plan.resume->path.c_str(),
                                   triaxial::stage_name(test.current_stage())));
        display.message(format("%s: resumed from %s at step %zu (t = %.4f s, stage %s)", r.label.c_str(),
                               plan.resume->path.c_str(), test.sim().step_count(), test.sim().time(),
                               triaxial::stage_name(test.current_stage())));
      }
      // Whether the next stage is `s` and the run goes that far.
      const auto next = [&](triaxial::stage s) { return test.current_stage() == s && s <= until; };
      if (next(triaxial::stage::consolidate)) {
        if (c.consolidated.empty() || test.resumed())
          test.consolidate();
        else
          test.use_consolidated(io::read_snapshot_csv(c.consolidated), c.consolidated);
        const auto& s = test.summary();
        display.message(format("%s: %zu grains, h0 = %.2f mm, packing fraction %.3f (bulk %s), dt = %.3g s",
                               r.label.c_str(), s.grains, 1e3 * s.initial_height, s.packing_fraction,
                               bulk_text(s).c_str(), s.time_step));
      }
      if (next(triaxial::stage::membrane)) {
        test.build_membrane();
        display.message(format("%s: membrane of %zu particles, %zu bonds", r.label.c_str(),
                               test.summary().membrane_particles, test.summary().bonds));
      }
      if (next(triaxial::stage::confine)) {
        test.confine();
        display.message(format("%s: confined at %.0f kPa after t = %.3f s", r.label.c_str(),
                               1e-3 * c.test.pressure, test.sim().time()));
      }
      if (next(triaxial::stage::shear)) test.shear();
      // Stopped after `until`: a checkpoint between the stages, from which --resume goes on.
      if (test.current_stage() != triaxial::stage::done) test.write_checkpoint();
    } catch (...) {
      try {
        r.timings = test.stage_timings();
      } catch (...) {  // the report must not replace the error that ended the test
      }
      throw;
    }
    r.timings = test.stage_timings();
    r.summary = test.summary();
    if (!test.rows().empty()) r.last = test.rows().back();
    for (const auto& w : r.summary.warnings) display.message(r.label + ": warning: " + w);
    write_run_summary(c.test.output_dir, c, plan.invocation, r.summary, r.last, until);
    // A whole test is complete in its outputs: its checkpoints would only rewind it (the
    // rejected ones stay for inspection).
    if (test.current_stage() == triaxial::stage::done)
      for (const auto& path : io::list_checkpoints(test.checkpoint_directory())) {
        std::error_code ec;
        std::filesystem::remove(path, ec);
      }
    r.ok = true;
  } catch (const interrupted_error& e) {
    r.interrupted = true;
    r.error = e.what();
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.wall_seconds = std::chrono::duration<double>(clock_type::now() - t0).count();
  return r;
}

/// One test with the protocol of its confinement (chosen here, once).
job_result run_test(const run_config& c, progress_display& display, std::size_t job,
                    const checkpoint_plan& plan, triaxial::stage until) {
  try {
    return with_protocol(c.confinement, [&]<class Protocol>(std::type_identity<Protocol>) {
      return run_test_with<Protocol>(c, display, job, plan, until);
    });
  } catch (const std::exception& e) {  // an unknown name, which the config reader refuses first
    job_result r;
    r.label = c.test.label;
    r.output_dir = c.test.output_dir;
    r.error = e.what();
    return r;
  }
}

/// Before any folder is made or claimed: the memory that `jobs` tests of this size need against
/// the machine's (memory_check.hpp), first, as a protocol sized beyond it may not be built; then
/// the protocol of `c`, built and let go: its checks of the parameters (the cross-key ones among
/// them). Throws what those throw.
void check_runnable(const run_config& c, std::size_t jobs = 1) {
  check_memory(c, jobs);
  triaxial::triaxial_params probe = c.test;
  probe.output_dir.clear();
  with_protocol(c.confinement, [&]<class Protocol>(std::type_identity<Protocol>) {
    const Protocol test(probe);
    return 0;
  });
}

/// The message and exit status of runs stopped by a signal.
/// `until` the last stage a run goes to ("shear": the whole test, which the hints need not say).
[[noreturn]] void throw_interrupted(const std::vector<job_result>& results, const std::string& until) {
  const std::string until_option = until == "shear" ? "" : " --until " + until;
  std::string text = std::string("stopped by ") + (stop_signal() == SIGTERM ? "SIGTERM" : "SIGINT");
  for (const auto& r : results) {
    if (r.interrupted)
      text += "\n  " + r.error + "\n  resume with: granulartriax run --resume " + r.output_dir + until_option;
    else if (r.not_started)
      text += "\n  " + r.label + ": not started; run it with: " + r.rerun;
    else if (r.ok)
      text += "\n  " + r.label + ": finished";
    else
      text += "\n  " + r.label + ": FAILED: " + r.error;
  }
  throw interrupted(text, 128 + (stop_signal() != 0 ? stop_signal() : SIGINT));
}

/// The status column of summary.csv: ok, failed, or the stage a run stopped after (--until).
const char* status_text(const job_result& r) {
  if (!r.ok) return "failed";
  return r.last_stage == triaxial::stage::shear ? "ok" : triaxial::stage_name(r.last_stage);
}

void print_result(std::ostream& out, const job_result& r) {
  const auto& s = r.summary;
  if (r.finished_earlier) {
    out << format("%s: finished earlier with these settings, not run again (%s/run_summary.toml; --overwrite "
                  "runs it anew): %zu grains, h0 %.2f mm, packing fraction %.3f (bulk %s), peak deviatoric "
                  "load %.2f N\n",
                  r.label.c_str(), r.output_dir.c_str(), s.grains, 1e3 * s.initial_height, s.packing_fraction,
                  bulk_text(s).c_str(), s.peak_deviatoric_load);
    return;
  }
  if (r.last_stage != triaxial::stage::shear) {
    out << format("%s: stopped after %s: %zu grains, h0 %.2f mm, packing fraction %.3f (bulk %s); wall "
                  "time %s\n  continue with: granulartriax run --resume %s\n",
                  r.label.c_str(), triaxial::stage_name(r.last_stage), s.grains, 1e3 * s.initial_height,
                  s.packing_fraction, bulk_text(s).c_str(), duration_text(r.wall_seconds).c_str(),
                  r.output_dir.c_str());
    out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
    return;
  }
  out << format(
      "%s: %zu grains + %zu membrane particles, h0 %.2f mm, packing fraction %.3f (bulk %s); peak "
      "deviatoric load %.2f N; at the end q = %.1f kPa, volumetric strain %.4f; max inertial number "
      "%.2g; peak overlap %.3g of the smaller radius; wall time %s\n",
      r.label.c_str(), s.grains, s.membrane_particles, 1e3 * s.initial_height, s.packing_fraction,
      bulk_text(s).c_str(), s.peak_deviatoric_load, 1e-3 * r.last.deviatoric_stress, r.last.volumetric_strain,
      s.max_inertial_number, s.peak_overlap_ratio, duration_text(r.wall_seconds).c_str());
  out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
}

struct run_options {
  std::string config, specimen = "mono3", size = "paper", output, resume, until = "shear";
  bool overwrite = false;
  std::vector<std::string> overrides;
  double checkpoint_minutes = 30;
  std::size_t checkpoint_steps = 0;
};

void add_checkpoint_options(CLI::App* app, double& minutes, std::size_t& steps) {
  app->add_option(
         "--checkpoint-minutes", minutes,
         "Write a checkpoint (OUTPUT/checkpoints) every so many minutes of wall time; 0: not by time")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  // (NonNegativeNumber reads the text: CLI11 2.1 turns "-1" into 2^64 - 1 for a size_t.)
  app->add_option("--checkpoint-steps", steps, "Write a checkpoint every so many steps; 0: not by steps")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

/// The --until option of run and paper.
void add_until_option(CLI::App* app, std::string& until) {
  app->add_option("--until", until,
                  "Stop after this stage (consolidate, membrane, confine, shear) with a checkpoint that "
                  "`run --resume` continues from")
      ->check(CLI::IsMember({"consolidate", "membrane", "confine", "shear"}))
      ->capture_default_str();
}

/// The --set option of run and paper.
void add_set_option(CLI::App* app, std::vector<std::string>& overrides) {
  app->add_option(
      "--set", overrides,
      "KEY=VALUE: a config key (as `run --help` lists them) set after the config file, e.g. --set "
      "confine.pressure=50e3; may be repeated");
}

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
              if (c.test.output_dir.empty()) c.test.output_dir = c.test.label;
              if (c.test.output_dir.empty())
                throw usage_error("no output folder: give --output, or `output` or `label` in the config");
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
  return {
      app, [o](std::ostream& out) {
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
        std::vector<std::string> names;       // the specimen of each run
        std::vector<std::uint64_t> run_seed;  // its seed
        for (const std::uint64_t seed : seeds)
          for (const auto& name : specimens) {
            names.push_back(name);
            run_seed.push_back(seed);
          }
        std::vector<run_config> configs;
        std::vector<checkpoint_plan> plans(names.size());
        std::vector<std::optional<io::good_checkpoint>> found(names.size());
        std::vector<output_folder_lock> locks;
        std::vector<job_result> results(names.size());
        std::vector<bool> to_run(names.size(), true);
        for (std::size_t k = 0; k < names.size(); ++k) {  // every config checked before any folder is claimed
          const std::string& name = names[k];
          run_config c = preset(name, o->size);
          std::vector<std::string> overrides = o->overrides;
          if (const auto set = seed_override(run_seed[k])) overrides.push_back(*set);
          apply_overrides(overrides, c);
          c.test.label = realisation_name(name, run_seed[k]);
          c.test.output_dir = (std::filesystem::path(o->output) / c.test.label).string();
          c.test.threads = 1;
          try {
            check_runnable(c, std::min<std::size_t>(static_cast<std::size_t>(o->jobs), names.size()));
          } catch (const std::exception& e) {
            const std::string at = locate_keys(c, e.what());
            throw error(name + ": " + (at.empty() ? "" : at + ": ") + e.what());
          }
          configs.push_back(c);
        }
        for (std::size_t k = 0; k < names.size(); ++k) {
          const run_config& c = configs[k];
          checkpoint_plan& plan = plans[k];
          plan.minutes = o->checkpoint_minutes;
          plan.steps = o->checkpoint_steps;
          plan.invocation.specimen = names[k];
          plan.invocation.size = o->size;
          plan.invocation.threads = 1;
          plan.invocation.overrides = o->overrides;
          if (const auto set = seed_override(run_seed[k])) plan.invocation.overrides.push_back(*set);
          require_recordable(plan.invocation);
          locks.emplace_back(c.test.output_dir);
          if (o->overwrite) {
            locks.back().require_empty(true);  // cleared below, once every folder is accepted
            continue;
          }
          // The same command again goes on: past a specimen finished with these settings, or
          // from a checkpoint of this very run; any other folder content is refused.
          if (const auto done = read_finished_run(c.test.output_dir, c);
              done && done->last_stage >= *stage_of_name(o->until)) {
            job_result& r = results[k];
            r.label = c.test.label;
            r.output_dir = c.test.output_dir;
            r.ok = r.finished_earlier = true;
            r.last_stage = done->last_stage;
            r.summary = done->summary;
            r.last = done->last;
            to_run[k] = false;
            continue;
          }
          // Another run's checkpoint (another size or --set) is skipped with its reason, as by
          // `run --resume`; with none of this run's, the folder is refused, naming it.
          std::vector<std::string> why;
          found[k] = io::newest_good_checkpoint(
              (std::filesystem::path(c.test.output_dir) / "checkpoints").string(), &why,
              same_run_as(encode(plan.invocation), "this `paper` command", "this `paper` command's"));
          if (found[k]) {
            plan.resume = &*found[k];
            continue;
          }
          for (const auto& w : why)
            if (w.find(": a checkpoint of another run: ") != std::string::npos)
              throw error(w + ": --overwrite starts " + names[k] + " anew");
          try {
            locks.back().require_empty(false);
          } catch (const error& e) {
            throw error(std::string(e.what()) + " (this specimen alone: paper --only " + names[k] +
                        " --seeds " + std::to_string(run_seed[k]) + " --overwrite)");
          }
        }
        for (std::size_t k = 0; k < locks.size(); ++k) {
          if (o->overwrite) locks[k].clear();
          locks[k].claim();
          if (!plans[k].resume && to_run[k]) write_folder_invocation(locks[k].dir(), plans[k].invocation);
        }
        install_stop_handlers();
        std::vector<std::string> labels;
        for (const auto& c : configs) labels.push_back(c.test.label);
        progress_display display(labels);
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> workers;
        for (int w = 0; w < std::min<int>(o->jobs, static_cast<int>(configs.size())); ++w)
          workers.emplace_back([&] {
            for (std::size_t k; (k = next++) < configs.size();) {
              if (!to_run[k]) continue;
              if (stop_signal() != 0) {  // stopped before this specimen began
                results[k].label = configs[k].test.label;
                results[k].not_started = true;
                results[k].rerun = "granulartriax paper --only " + plans[k].invocation.specimen +
                                   " --seeds " + std::to_string(run_seed[k]) + " --size " + o->size +
                                   " --output " + o->output;
                for (const auto& set : o->overrides) results[k].rerun += " --set '" + set + "'";
                if (o->until != "shear") results[k].rerun += " --until " + o->until;
                continue;
              }
              results[k] = run_test(configs[k], display, k, plans[k], *stage_of_name(o->until));
            }
          });
        for (auto& w : workers) w.join();
        display.finish();
        if (stop_signal() != 0) {
          for (const auto& r : results)
            if (!r.timings.empty()) out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
          throw_interrupted(results, o->until);
        }
        std::string csv =
            "specimen,grains,membrane_particles,initial_height,packing_fraction,bulk_packing_fraction,"
            "peak_deviatoric_"
            "load,"
            "final_deviatoric_stress,final_volumetric_strain,max_inertial_number,peak_overlap_ratio,wall_"
            "seconds,"
            "status\n";
        std::size_t failed = 0;
        for (const auto& r : results) {
          if (r.ok)
            print_result(out, r);
          else {
            ++failed;
            out << r.label << ": FAILED: " << r.error << "\n";
            if (!r.timings.empty()) out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
          }
          csv += format("%s,%zu,%zu,%.9g,%.6g,%.6g,%.9g,%.9g,%.9g,%.6g,%.6g,%.1f,%s\n", r.label.c_str(),
                        r.summary.grains, r.summary.membrane_particles, r.summary.initial_height,
                        r.summary.packing_fraction, r.summary.bulk_packing_fraction,
                        r.summary.peak_deviatoric_load, r.last.deviatoric_stress, r.last.volumetric_strain,
                        r.summary.max_inertial_number, r.summary.peak_overlap_ratio, r.wall_seconds,
                        status_text(r));
        }
        std::filesystem::create_directories(o->output);
        write_text_file((std::filesystem::path(o->output) / "summary.csv").string(), csv);
        out << "summary in " << (std::filesystem::path(o->output) / "summary.csv").string() << "\n";
        if (failed)
          throw error(std::to_string(failed) + " of " + std::to_string(results.size()) + " specimens failed");
      }};
}

}  // namespace granulartriax::tool
