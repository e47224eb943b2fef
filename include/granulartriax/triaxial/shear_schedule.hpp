// SPDX-License-Identifier: MIT
// The shear stage's schedule (paper §3: the top platen moved down at a constant rate): where the
// stroke ends, when the snapshots are due, how many steps may run before the next of them.
#pragma once

#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace granulartriax::triaxial {

/// The stroke grows by v dt a step; an event at stroke s is reached by the step whose stroke
/// passes s less a fraction of v dt (half of it for the end, a quarter for a snapshot), so
/// rounding in the platen's position neither skips an event nor adds a step.
class shear_schedule {
public:
  /// `speed` v [m/s], `time_step` dt [s], `stroke` the end [m], `snapshot_strokes` [m] in any order.
  shear_schedule(real speed, real time_step, real stroke, std::vector<real> snapshot_strokes)
      : m_v(speed), m_dt(time_step), m_stroke(stroke), m_snapshots(std::move(snapshot_strokes)) {
    std::sort(m_snapshots.begin(), m_snapshots.end());
  }

  /// Whether `stroke` [m] ends the stage.
  [[nodiscard]] bool at_end(real stroke) const { return stroke >= m_stroke - 0.5 * m_v * m_dt; }

  /// Steps that may run from `stroke` [m] before the end or the snapshot `next` (an index into
  /// the sorted strokes), all of them 2 steps short of where the stroke would reach it; at least 1.
  [[nodiscard]] std::size_t steps_before_event(real stroke, std::size_t next) const {
    std::size_t steps = steps_short_of(m_stroke - 0.5 * m_v * m_dt, stroke);
    if (next < m_snapshots.size())
      steps = std::min(steps, steps_short_of(m_snapshots[next] - 0.25 * m_v * m_dt, stroke));
    return steps;
  }

  /// Calls `write(s)` for every snapshot stroke s from `next` on that `stroke` [m] has reached,
  /// advancing `next`.
  template <class Write>
  void write_due(real stroke, std::size_t& next, Write&& write) const {
    while (next < m_snapshots.size() && stroke >= m_snapshots[next] - 0.25 * m_v * m_dt)
      write(m_snapshots[next++]);
  }

  /// Calls `write(s)` for every snapshot stroke from `next` on (those at the full stroke).
  template <class Write>
  void write_rest(std::size_t& next, Write&& write) const {
    while (next < m_snapshots.size()) write(m_snapshots[next++]);
  }

private:
  [[nodiscard]] std::size_t steps_short_of(real target, real stroke) const {
    const real left = std::floor((target - stroke) / (m_v * m_dt)) - 2;
    return left >= 1 ? static_cast<std::size_t>(std::min<real>(left, 1e9)) : std::size_t(1);
  }

  real m_v, m_dt, m_stroke;
  std::vector<real> m_snapshots;
};

}  // namespace granulartriax::triaxial
