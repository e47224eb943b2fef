// SPDX-License-Identifier: MIT
// The progress of `run` and `paper` on stderr: a bar per test redrawn in place on a terminal
// (stage, stroke, simulated time, time left), a plain line per tenth of each test otherwise.
#pragma once

#include "tool_support.hpp"

#include <granulartriax/triaxial/parameters.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// Share of a whole test's wall time each stage takes, roughly, for the time-left estimate.
inline real overall_fraction(const triaxial::progress_info& i) {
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

inline std::string duration_text(double s) {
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
      j.start = std::chrono::steady_clock::now();
      j.fraction0 = j.fraction;  // a resumed run starts part of the way
    }
    j.stroke = i.stroke;
    j.stroke_end = stroke_end;
    j.time = i.time;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - j.start).count();
    // From this process's own progress: a resumed run did the part before it elsewhere.
    const real done = j.fraction - j.fraction0;
    j.left = done > 0.02 ? elapsed * (1 - j.fraction) / done : -1;
    if (m_tty) {
      const auto now = std::chrono::steady_clock::now();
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
    std::chrono::steady_clock::time_point start;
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
  std::chrono::steady_clock::time_point m_last{};
};

}  // namespace granulartriax::tool
