// SPDX-License-Identifier: MIT
// Many triaxial tests from one command: run_queue.hpp.
#include "run_queue.hpp"

#include "config_reader.hpp"
#include "output_folder.hpp"
#include "provenance.hpp"
#include "stage_breakdown.hpp"

#include <granulartriax/io/checkpoint_file.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <optional>
#include <thread>

namespace granulartriax::tool {

std::vector<job_result> run_queue(const std::vector<queued_run>& runs, const queue_options& o,
                                  std::ostream& out) {
  const std::size_t n = runs.size();
  const auto until = *stage_of_name(o.until);
  // Every config checked before any folder is claimed.
  for (const auto& run : runs) {
    try {
      check_runnable(run.config, std::min<std::size_t>(static_cast<std::size_t>(o.jobs), n));
    } catch (const std::exception& e) {
      const std::string at = locate_keys(run.config, e.what());
      throw error(run.config.test.label + ": " + (at.empty() ? "" : at + ": ") + e.what());
    }
  }
  std::vector<checkpoint_plan> plans(n);
  std::vector<std::optional<io::good_checkpoint>> found(n);
  std::vector<output_folder_lock> locks;
  std::vector<job_result> results(n);
  std::vector<bool> to_run(n, true);
  for (std::size_t k = 0; k < n; ++k) {
    const run_config& c = runs[k].config;
    checkpoint_plan& plan = plans[k];
    plan.minutes = o.checkpoint_minutes;
    plan.steps = o.checkpoint_steps;
    plan.invocation = runs[k].invocation;
    require_recordable(plan.invocation);
    locks.emplace_back(c.test.output_dir);
    if (o.overwrite) {
      locks.back().require_empty(true);  // cleared below, once every folder is accepted
      continue;
    }
    // The same command again goes on: past a test finished with these settings, or from a
    // checkpoint of this very run; any other folder content is refused.
    if (const auto done = read_finished_run(c.test.output_dir, c); done && done->last_stage >= until) {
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
    found[k] = io::newest_good_checkpoint((std::filesystem::path(c.test.output_dir) / "checkpoints").string(),
                                          &why, same_run_as(encode(plan.invocation), o.who, o.who + "'s"));
    if (found[k]) {
      plan.resume = &*found[k];
      continue;
    }
    for (const auto& w : why)
      if (w.find(": a checkpoint of another run: ") != std::string::npos)
        throw error(w + ": --overwrite starts " + runs[k].name + " anew");
    try {
      locks.back().require_empty(false);
    } catch (const error& e) {
      throw error(std::string(e.what()) + " (" + runs[k].alone + ")");
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (o.overwrite) locks[k].clear();
    locks[k].claim();
    if (!plans[k].resume && to_run[k]) write_folder_invocation(locks[k].dir(), plans[k].invocation);
  }
  install_stop_handlers();
  std::vector<std::string> labels;
  for (const auto& run : runs) labels.push_back(run.config.test.label);
  progress_display display(labels);
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < std::min<int>(o.jobs, static_cast<int>(n)); ++w)
    workers.emplace_back([&] {
      for (std::size_t k; (k = next++) < n;) {
        if (!to_run[k]) continue;
        if (stop_signal() != 0) {  // stopped before this test began
          results[k].label = runs[k].config.test.label;
          results[k].not_started = true;
          results[k].rerun = runs[k].rerun;
          continue;
        }
        results[k] = run_test(runs[k].config, display, k, plans[k], until);
      }
    });
  for (auto& w : workers) w.join();
  display.finish();
  if (stop_signal() != 0) {
    for (const auto& r : results)
      if (!r.timings.empty()) out << stage_breakdown_text(r.label, r.timings, peak_resident_bytes());
    throw_interrupted(results, o.until);
  }
  std::string csv =
      "specimen,grains,membrane_particles,initial_height,packing_fraction,bulk_packing_fraction,"
      "peak_deviatoric_load,final_deviatoric_stress,final_volumetric_strain,max_inertial_number,"
      "peak_overlap_ratio,wall_seconds,status\n";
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
                  r.summary.packing_fraction, r.summary.bulk_packing_fraction, r.summary.peak_deviatoric_load,
                  r.last.deviatoric_stress, r.last.volumetric_strain, r.summary.max_inertial_number,
                  r.summary.peak_overlap_ratio, r.wall_seconds, status_text(r));
  }
  std::filesystem::create_directories(o.output);
  write_text_file((std::filesystem::path(o.output) / "summary.csv").string(), csv);
  out << "summary in " << (std::filesystem::path(o.output) / "summary.csv").string() << "\n";
  if (failed) throw error(std::to_string(failed) + " of " + std::to_string(n) + " tests failed");
  return results;
}

}  // namespace granulartriax::tool
