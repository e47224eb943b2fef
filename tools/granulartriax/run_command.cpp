// SPDX-License-Identifier: MIT
// `granulartriax run CONFIG.toml`: one triaxial test; `granulartriax paper`: the paper's five
// specimens. A progress bar on a terminal, plain lines otherwise.
#include "checkpointing.hpp"
#include "protocols.hpp"
#include "provenance.hpp"
#include "run_config.hpp"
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

/// Share of a whole test's wall time each stage takes, roughly, for the time-left estimate.
real overall_fraction(const triaxial::progress_info& i) {
  switch (i.at) {
  case triaxial::stage::consolidate:
    return 0.10 * i.fraction;
  case triaxial::stage::membrane:
    return 0.10;
  case triaxial::stage::confine:
    return 0.10 + 0.25 * i.fraction;
  case triaxial::stage::shear:
    return 0.35 + 0.65 * i.fraction;
  case triaxial::stage::done:
    return 1;
  }
  return 0;
}

std::string duration_text(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return format("%ldh%02ldm", t / 3600, (t / 60) % 60);
  if (t >= 60) return format("%ldm%02lds", t / 60, t % 60);
  return format("%lds", t);
}

/// Progress of one or several tests on stderr: a bar redrawn in place on a terminal, a plain
/// line per tenth of each test otherwise.
class progress_display {
public:
  explicit progress_display(std::vector<std::string> labels)
      : m_tty(::isatty(STDERR_FILENO) == 1), m_jobs(labels.size()) {
    for (std::size_t k = 0; k < labels.size(); ++k) m_jobs[k].label = std::move(labels[k]);
  }

  void update(std::size_t job, const triaxial::progress_info& i, real stroke_end) {
    std::lock_guard lock(m_mutex);
    job_state& j = m_jobs[job];
    j.at = i.at;
    j.fraction = overall_fraction(i);
    if (!j.started) {
      j.started = true;
      j.start = clock_type::now();
      j.fraction0 = j.fraction;  // a resumed run starts part of the way
    }
    j.stroke = i.stroke;
    j.stroke_end = stroke_end;
    j.time = i.time;
    const double elapsed = std::chrono::duration<double>(clock_type::now() - j.start).count();
    // From this process's own progress: a resumed run did the part before it elsewhere.
    const real done = j.fraction - j.fraction0;
    j.left = done > 0.02 ? elapsed * (1 - j.fraction) / done : -1;
    if (m_tty) {
      const auto now = clock_type::now();
      if (now - m_last < std::chrono::milliseconds(200) && i.at != triaxial::stage::done) return;
      m_last = now;
      draw();
    } else {
      const int tenth = static_cast<int>(10 * j.fraction);
      if (tenth == j.printed && i.at != triaxial::stage::done) return;
      j.printed = tenth;
      std::fprintf(stderr, "%s: %-11s %3.0f%%  stroke %.2f/%.2f mm  t = %.4f s  time left %s\n",
                   j.label.c_str(), triaxial::stage_name(j.at), 100 * j.fraction, 1e3 * j.stroke,
                   1e3 * j.stroke_end, j.time, duration_text(j.left).c_str());
    }
  }

  void message(const std::string& text) {
    std::lock_guard lock(m_mutex);
    if (m_tty) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s\n", text.c_str());
    if (m_tty) draw();
  }

  void finish() {
    std::lock_guard lock(m_mutex);
    if (m_tty) {
      draw();
      std::fprintf(stderr, "\n");
    }
  }

private:
  struct job_state {
    std::string label;
    bool started = false;
    clock_type::time_point start;
    triaxial::stage at = triaxial::stage::consolidate;
    real fraction = 0, stroke = 0, stroke_end = 0, time = 0;
    real fraction0 = 0;  ///< at this process's first update
    double left = -1;
    int printed = -1;
  };

  void draw() {
    std::string line;
    if (m_jobs.size() == 1) {
      const job_state& j = m_jobs[0];
      const int width = 30, filled = static_cast<int>(width * j.fraction);
      line = format("%s [%s%s] %3.0f%% %-11s stroke %.2f/%.2f mm  t = %.3f s  left %s", j.label.c_str(),
                    std::string(static_cast<std::size_t>(filled), '#').c_str(),
                    std::string(static_cast<std::size_t>(width - filled), '.').c_str(), 100 * j.fraction,
                    triaxial::stage_name(j.at), 1e3 * j.stroke, 1e3 * j.stroke_end, j.time,
                    duration_text(j.left).c_str());
    } else {
      for (const job_state& j : m_jobs) {
        if (!line.empty()) line += " | ";
        line += j.started ? format("%s %s %.0f%% %s", j.label.c_str(), triaxial::stage_name(j.at),
                                   100 * j.fraction, duration_text(j.left).c_str())
                          : j.label + " waiting";
      }
    }
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    std::fflush(stderr);
  }

  bool m_tty;
  std::vector<job_state> m_jobs;
  std::mutex m_mutex;
  clock_type::time_point m_last{};
};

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
  std::vector<triaxial::stage_timing> timings;  ///< what each stage took in this process
};

/// How often checkpoints are written, and the invocation they record.
struct checkpoint_plan {
  double minutes = 30;    ///< wall time between checkpoints (0: not by time)
  std::size_t steps = 0;  ///< steps between checkpoints (0: not by steps)
  run_invocation invocation;
  const io::good_checkpoint* resume = nullptr;  ///< continue from this one
};

/// One test with the protocol `Protocol`.
template <class Protocol>
job_result run_test_with(const run_config& c, progress_display& display, std::size_t job,
                         const checkpoint_plan& plan) {
  job_result r;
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
        display.message(format("%s: resumed from %s at step %zu (t = %.4f s, stage %s)", r.label.c_str(),
                               plan.resume->path.c_str(), test.sim().step_count(), test.sim().time(),
                               triaxial::stage_name(test.current_stage())));
      }
      if (test.current_stage() == triaxial::stage::consolidate) {
        if (c.consolidated.empty() || test.resumed())
          test.consolidate();
        else
          test.use_consolidated(io::read_snapshot_csv(c.consolidated), c.consolidated);
        const auto& s = test.summary();
        display.message(format("%s: %zu grains, h0 = %.2f mm, packing fraction %.3f (bulk %.3f), dt = %.3g s",
                               r.label.c_str(), s.grains, 1e3 * s.initial_height, s.packing_fraction,
                               s.bulk_packing_fraction, s.time_step));
      }
      if (test.current_stage() == triaxial::stage::membrane) {
        test.build_membrane();
        display.message(format("%s: membrane of %zu particles, %zu bonds", r.label.c_str(),
                               test.summary().membrane_particles, test.summary().bonds));
      }
      if (test.current_stage() == triaxial::stage::confine) {
        test.confine();
        display.message(format("%s: confined at %.0f kPa after t = %.3f s", r.label.c_str(),
                               1e-3 * c.test.pressure, test.sim().time()));
      }
      if (test.current_stage() == triaxial::stage::shear) test.shear();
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
    write_run_summary(c.test.output_dir, c, plan.invocation, r.summary, r.last);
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
                    const checkpoint_plan& plan) {
  try {
    return with_protocol(c.confinement, [&]<class Protocol>(std::type_identity<Protocol>) {
      return run_test_with<Protocol>(c, display, job, plan);
    });
  } catch (const std::exception& e) {  // an unknown name, which the config reader refuses first
    job_result r;
    r.label = c.test.label;
    r.output_dir = c.test.output_dir;
    r.error = e.what();
    return r;
  }
}

/// The message and exit status of runs stopped by a signal.
[[noreturn]] void throw_interrupted(const std::vector<job_result>& results) {
  std::string text = std::string("stopped by ") + (stop_signal() == SIGTERM ? "SIGTERM" : "SIGINT");
  for (const auto& r : results) {
    if (r.interrupted)
      text += "\n  " + r.error + "\n  resume with: granulartriax run --resume " + r.output_dir;
    else if (r.not_started)
      text += "\n  " + r.label + ": not started; run it with: " + r.rerun;
    else if (r.ok)
      text += "\n  " + r.label + ": finished";
    else
      text += "\n  " + r.label + ": FAILED: " + r.error;
  }
  throw interrupted(text, 128 + (stop_signal() != 0 ? stop_signal() : SIGINT));
}

/// Reads the text of a config file (kept in the checkpoints, so that --resume rebuilds it).
std::string config_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io_error(path, 0, "", "cannot open the config file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void print_result(std::ostream& out, const job_result& r) {
  const auto& s = r.summary;
  out << format(
      "%s: %zu grains + %zu membrane particles, h0 %.2f mm, packing fraction %.3f (bulk %.3f); peak "
      "deviatoric load "
      "%.2f N; at the end q = %.1f kPa, volumetric strain %.4f; max inertial number %.2g; peak overlap %.3g "
      "of "
      "the smaller radius; wall time %s\n",
      r.label.c_str(), s.grains, s.membrane_particles, 1e3 * s.initial_height, s.packing_fraction,
      s.bulk_packing_fraction, s.peak_deviatoric_load, 1e-3 * r.last.deviatoric_stress,
      r.last.volumetric_strain, s.max_inertial_number, s.peak_overlap_ratio,
      duration_text(r.wall_seconds).c_str());
  out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
}

struct run_options {
  std::string config, specimen = "mono3", size = "paper", output, resume;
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
  app->add_option("--checkpoint-steps", steps, "Write a checkpoint every so many steps; 0: not by steps")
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
  std::string size = "quick", output = "triaxial";
  std::vector<std::string> overrides;
  std::vector<std::string> only;
  int jobs = 2;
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
  add_checkpoint_options(app, o->checkpoint_minutes, o->checkpoint_steps);
  app->footer(config_help());
  return {app, [o](std::ostream& out) {
            checkpoint_plan plan;
            plan.minutes = o->checkpoint_minutes;
            plan.steps = o->checkpoint_steps;
            std::optional<io::good_checkpoint> found;
            run_config c;
            if (!o->resume.empty()) {
              const std::string dir = (std::filesystem::path(o->resume) / "checkpoints").string();
              std::vector<std::string> why;
              found = io::newest_good_checkpoint(dir, &why);
              if (!found) {
                std::string text = "no good checkpoint in " + dir + " to resume from";
                for (const auto& w : why) text += "\n  " + w;
                throw error(text);
              }
              plan.invocation =
                  decode_invocation(triaxial::checkpoint_note(found->payload, found->path), found->path);
              plan.resume = &*found;
              c = config_of(plan.invocation);
              c.test.output_dir = o->resume;
            } else {
              c = preset(o->specimen, o->size);
              plan.invocation.specimen = o->specimen;
              plan.invocation.size = o->size;
              plan.invocation.config_path = o->config;
              if (!o->config.empty()) {
                plan.invocation.config_text = config_text(o->config);
                apply_config(plan.invocation.config_text, o->config, c);
              }
              plan.invocation.overrides = o->overrides;
              apply_overrides(o->overrides, c);
              if (!o->output.empty()) c.test.output_dir = o->output;
              if (c.test.output_dir.empty()) c.test.output_dir = c.test.label;
              refuse_earlier_checkpoints(c.test.output_dir);
            }
            install_stop_handlers();
            progress_display display({c.test.label});
            const job_result r = run_test(c, display, 0, plan);
            display.finish();
            if (!r.ok && !r.timings.empty())
              out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
            if (r.interrupted) throw_interrupted({r});
            if (!r.ok) throw error((o->config.empty() ? std::string() : o->config + ": ") + r.error);
            print_result(out, r);
            out << "files in " << c.test.output_dir << "\n";
          }};
}

command add_paper_command(CLI::App& parent) {
  auto o = std::make_shared<paper_options>();
  CLI::App* app = parent.add_subcommand(
      "paper", "Run the paper's five specimens at 100 kPa (mono3, mono5, seg4-3, seg4.5-3, seg5-3)");
  app->add_option("--size", o->size, "quick (minutes) or paper (the paper's dimensions and rate: days)")
      ->capture_default_str();
  app->add_option("--output", o->output, "Output folder; one sub-folder per specimen, and summary.csv")
      ->capture_default_str();
  app->add_option("--jobs", o->jobs, "Specimens run at once (one thread each)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--only", o->only, "Run only these specimens")->delimiter(',');
  add_checkpoint_options(app, o->checkpoint_minutes, o->checkpoint_steps);
  add_set_option(app, o->overrides);
  return {app, [o](std::ostream& out) {
            std::vector<run_config> configs;
            std::vector<checkpoint_plan> plans;
            for (const auto& name : o->only.empty() ? paper_specimens() : o->only) {
              run_config c = preset(name, o->size);
              apply_overrides(o->overrides, c);
              c.test.output_dir = (std::filesystem::path(o->output) / name).string();
              c.test.threads = 1;
              refuse_earlier_checkpoints(c.test.output_dir);
              configs.push_back(c);
              checkpoint_plan& plan = plans.emplace_back();
              plan.minutes = o->checkpoint_minutes;
              plan.steps = o->checkpoint_steps;
              plan.invocation.specimen = name;
              plan.invocation.size = o->size;
              plan.invocation.threads = 1;
              plan.invocation.overrides = o->overrides;
            }
            install_stop_handlers();
            std::vector<std::string> labels;
            for (const auto& c : configs) labels.push_back(c.test.label);
            progress_display display(labels);
            std::vector<job_result> results(configs.size());
            std::atomic<std::size_t> next{0};
            std::vector<std::thread> workers;
            for (int w = 0; w < std::min<int>(o->jobs, static_cast<int>(configs.size())); ++w)
              workers.emplace_back([&] {
                for (std::size_t k; (k = next++) < configs.size();) {
                  if (stop_signal() != 0) {  // stopped before this specimen began
                    results[k].label = configs[k].test.label;
                    results[k].not_started = true;
                    results[k].rerun = "granulartriax paper --only " + plans[k].invocation.specimen +
                                       " --size " + o->size + " --output " + o->output;
                    for (const auto& set : o->overrides) results[k].rerun += " --set '" + set + "'";
                    continue;
                  }
                  results[k] = run_test(configs[k], display, k, plans[k]);
                }
              });
            for (auto& w : workers) w.join();
            display.finish();
            if (stop_signal() != 0) {
              for (const auto& r : results)
                if (!r.timings.empty())
                  out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
              throw_interrupted(results);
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
                if (!r.timings.empty())
                  out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
              }
              csv += format("%s,%zu,%zu,%.9g,%.6g,%.6g,%.9g,%.9g,%.9g,%.6g,%.6g,%.1f,%s\n", r.label.c_str(),
                            r.summary.grains, r.summary.membrane_particles, r.summary.initial_height,
                            r.summary.packing_fraction, r.summary.bulk_packing_fraction,
                            r.summary.peak_deviatoric_load, r.last.deviatoric_stress,
                            r.last.volumetric_strain, r.summary.max_inertial_number,
                            r.summary.peak_overlap_ratio, r.wall_seconds, r.ok ? "ok" : "failed");
            }
            std::filesystem::create_directories(o->output);
            write_text_file((std::filesystem::path(o->output) / "summary.csv").string(), csv);
            out << "summary in " << (std::filesystem::path(o->output) / "summary.csv").string() << "\n";
            if (failed)
              throw error(std::to_string(failed) + " of " + std::to_string(results.size()) +
                          " specimens failed");
          }};
}

}  // namespace granulartriax::tool
