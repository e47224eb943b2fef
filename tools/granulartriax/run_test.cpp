// SPDX-License-Identifier: MIT
// One triaxial test as the tool runs it: run_test.hpp.
#include "run_test.hpp"

#include "memory_check.hpp"
#include "protocols.hpp"
#include "provenance.hpp"
#include "stage_breakdown.hpp"

#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>

#include <chrono>
#include <csignal>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>

namespace granulartriax::tool {
namespace {

using clock_type = std::chrono::steady_clock;

/// The bulk packing fraction as text: "-" where the specimen has no bulk (a mould less than 4
/// mean diameters across or a specimen less than 4 high: bulk_packing_fraction 0).
std::string bulk_text(const triaxial::triaxial_summary& s) {
  return s.bulk_packing_fraction > 0 ? format("%.3f", s.bulk_packing_fraction) : std::string("-");
}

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

}  // namespace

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

void check_runnable(const run_config& c, std::size_t jobs) {
  check_memory(c, jobs);
  triaxial::triaxial_params probe = c.test;
  probe.output_dir.clear();
  with_protocol(c.confinement, [&]<class Protocol>(std::type_identity<Protocol>) {
    const Protocol test(probe);
    return 0;
  });
}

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

void add_until_option(CLI::App* app, std::string& until) {
  app->add_option("--until", until,
                  "Stop after this stage (consolidate, membrane, confine, shear) with a checkpoint that "
                  "`run --resume` continues from")
      ->check(CLI::IsMember({"consolidate", "membrane", "confine", "shear"}))
      ->capture_default_str();
}

void add_set_option(CLI::App* app, std::vector<std::string>& overrides) {
  app->add_option(
      "--set", overrides,
      "KEY=VALUE: a config key (as `run --help` lists them) set after the config file, e.g. --set "
      "confine.pressure=50e3; may be repeated");
}

}  // namespace granulartriax::tool
