// SPDX-License-Identifier: MIT
// Settling under gravity until a stated kinetic-energy criterion holds.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/simulation/diagnostics.hpp>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace granulartriax::triaxial {

/// Settled means: the mean kinetic energy per particle is below `energy_ratio` times m g d of a
/// mean particle (the energy of lifting it by one diameter), checked every `check_every` steps,
/// after at least `min_time` [s].
struct settle_criterion {
  real energy_ratio = 1e-5;  ///< [-]
  real min_time = 0.01;      ///< [s]
  real max_time = 2.0;       ///< [s]; beyond it a convergence_error is thrown
  std::size_t check_every = 200;
};

/// What settle() observed.
struct settle_result {
  real time = 0;  ///< simulated time spent settling [s]
  std::size_t steps = 0;
  real kinetic_energy = 0;  ///< at the end [J]
  real threshold = 0;       ///< the energy the criterion compared with [J]
};

/// Where a settle began: a settle interrupted by a checkpoint continues from it.
struct settle_start {
  real time = 0;         ///< simulated time at the start [s]
  std::size_t step = 0;  ///< step count at the start
};

/// Runs `sim` until the criterion holds, counting time and checks from `from` (the state at
/// the start of this settle, earlier than now when it is resumed), and calls `after_step()`
/// after every step that did not end it (a checkpoint opportunity). Throws convergence_error
/// after max_time.
template <class Simulation, class AfterStep>
settle_result settle(Simulation& sim, const settle_criterion& c, settle_start from, AfterStep&& after_step) {
  if (c.check_every == 0) throw config_error("granulartriax::settle: check_every must be >= 1 step");
  const auto& s = sim.particles();
  if (s.size() == 0) return {};
  real mass = 0, diameter = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    mass += s.mass(i);
    diameter += 2 * s.radius[i];
  }
  diameter /= static_cast<real>(s.size());
  const real g = sim.params().gravity.norm() > 0 ? sim.params().gravity.norm() : real(9.81);
  // N times (energy_ratio m g d) of a mean particle = energy_ratio (sum m) g d_mean.
  const real threshold = c.energy_ratio * mass * g * diameter;
  const auto max_steps = static_cast<std::size_t>(std::ceil(c.max_time / sim.time_step()));
  bool ok = false;
  for (std::size_t done = sim.step_count() - from.step; done < max_steps;) {
    sim.step();
    ++done;
    if (done % c.check_every == 0 && sim.time() - from.time >= c.min_time &&
        simulation::kinetic_energy(s) < threshold) {
      ok = true;
      break;
    }
    after_step();
  }
  settle_result r{sim.time() - from.time, sim.step_count() - from.step, simulation::kinetic_energy(s),
                  threshold};
  if (!ok) {
    char text[256];
    std::snprintf(
        text, sizeof text,
        "granulartriax::settle: kinetic energy %.3g J still above %.3g J (energy_ratio %g) after %g s "
        "(max_time)",
        r.kinetic_energy, threshold, c.energy_ratio, c.max_time);
    throw convergence_error(text);
  }
  return r;
}

/// Runs `sim` until the criterion holds. Throws convergence_error after max_time.
template <class Simulation>
settle_result settle(Simulation& sim, const settle_criterion& c = {}) {
  return settle(sim, c, settle_start{sim.time(), sim.step_count()}, [] {});
}

}  // namespace granulartriax::triaxial
