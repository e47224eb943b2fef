// SPDX-License-Identifier: MIT
// The table `granulartriax run` and `paper` print at the end of every test: wall time by stage
// and, inside each stage, the share of every phase of the step (contacts, integration,
// neighbour list, each force hook: bonds, confinement, platen ties), and the peak memory.
#pragma once

#include "tool_support.hpp"

#include <granulartriax/triaxial/parameters.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// Peak resident memory of this process [bytes] (getrusage; 0 if unavailable).
inline std::size_t peak_resident_bytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

/// The breakdown of `timings` as a text table, one line per stage. Columns: wall time, steps,
/// particles, particle-steps per second of the steps, then the share of the stage's wall time of
/// each phase; "other" is what the stage did outside its steps (building the membrane, writing
/// snapshots and checkpoints, settle checks); on several threads, the imbalance of the contacts
/// phase (step_profile::kernel_imbalance()).
inline std::string stage_breakdown_text(const std::string& label,
                                        const std::vector<triaxial::stage_timing>& timings,
                                        std::size_t peak_bytes) {
  std::vector<std::string> hook_names;
  for (const auto& t : timings)
    for (const auto& h : t.steps.hooks)
      if (std::find(hook_names.begin(), hook_names.end(), h.name) == hook_names.end())
        hook_names.push_back(h.name);
  std::size_t particles = 0;
  for (const auto& t : timings) particles = std::max(particles, t.particles);
  std::string text = label + ": wall time by stage (this process";
  // The peak is the whole process's: with several tests at once (paper --jobs) it is shared.
  if (peak_bytes > 0)
    text += format("; peak resident memory of the process %.1f MB", 1e-6 * static_cast<double>(peak_bytes)) +
            (particles > 0 ? format(", %.2f kB per particle of this test",
                                    1e-3 * static_cast<double>(peak_bytes) / static_cast<double>(particles))
                           : std::string());
  text += ")\n";
  std::string head = format("  %-11s %9s %9s %9s %12s %9s %9s %10s", "stage", "wall [s]", "steps",
                            "particles", "p-steps/s", "contacts", "integrate", "neighbours");
  for (const auto& n : hook_names)
    head += format(" %*s", static_cast<int>(std::max<std::size_t>(n.size(), 6)), n.c_str());
  head += format(" %8s %9s %7s %9s\n", "checks", "observers", "other", "imbalance");
  text += head;
  bool threaded = false;
  for (const auto& t : timings) {
    const auto& p = t.steps;
    const double wall = t.wall_seconds > 0 ? t.wall_seconds : 1;
    auto share = [&](double s) { return format("%.1f%%", 100 * s / wall); };
    const double step_seconds = p.total();
    text += format("  %-11s %9.1f %9zu %9zu %12.3g %9s %9s %10s",
                   (std::string(triaxial::stage_name(t.at)) + (t.completed ? "" : "*")).c_str(),
                   t.wall_seconds, p.steps, t.particles,
                   step_seconds > 0
                       ? static_cast<double>(t.particles) * static_cast<double>(p.steps) / step_seconds
                       : 0.0,
                   share(p.contacts).c_str(), share(p.integrate).c_str(), share(p.neighbours).c_str());
    for (const auto& n : hook_names) {
      double s = 0;
      for (const auto& h : p.hooks)
        if (h.name == n) s += h.seconds;
      text += format(" %*s", static_cast<int>(std::max<std::size_t>(n.size(), 6)), share(s).c_str());
    }
    const std::string imbalance = p.active_threads() > 1 ? format("%.2f", p.kernel_imbalance()) : "-";
    text += format(" %8s %9s %7s %9s\n", share(p.checks).c_str(), share(p.observers).c_str(),
                   share(std::max(0.0, t.wall_seconds - step_seconds)).c_str(), imbalance.c_str());
    threaded = threaded || p.active_threads() > 1;
  }
  if (threaded)
    text +=
        "  imbalance: the slowest thread's contact kernels over the mean of all threads' (1.00: balanced;\n"
        "  a thread with fewer contacts in its block waits for the others)\n";
  bool partial = false;
  for (const auto& t : timings) partial = partial || !t.completed;
  if (partial) text += "  * ended by an error or an interrupt\n";
  return text;
}

}  // namespace granulartriax::tool
