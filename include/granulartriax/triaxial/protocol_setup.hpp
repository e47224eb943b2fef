// SPDX-License-Identifier: MIT
// What the triaxial protocol derives from its parameters before it runs: their checks and the
// simulation's own parameters (the time step from the Rayleigh steps, the domain, the limits).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/integrate/time_step.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/specimen.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// The smallest grain radius of the planned layers [m].
[[nodiscard]] inline real smallest_radius(const std::vector<layer_plan>& plan) {
  real r_min = plan.front().radius_min;
  for (const auto& l : plan) r_min = std::min(r_min, l.radius_min);
  return r_min;
}

/// Throws config_error naming the first parameter out of range (`plan`: the specimen's layers).
template <class Bond>
void validate_params(const basic_triaxial_params<Bond>& p, const std::vector<layer_plan>& plan) {
  const std::string who = "granulartriax::triaxial: ";
  auto positive = [&](real x, const char* name, const char* unit) {
    if (!(x > 0) || !std::isfinite(x))
      throw config_error(who + name + " must be positive, got " + std::to_string(x) + " " + unit);
  };
  positive(p.pressure, "pressure", "Pa");
  positive(p.ramp_time, "ramp_time", "s");
  positive(p.loading_rate, "loading_rate", "m/s");
  positive(p.rate_scale, "rate_scale", "");
  positive(p.stroke, "stroke", "m");
  positive(p.membrane_particle_radius, "membrane_particle_radius", "m");
  positive(p.platen_max_speed, "platen_max_speed", "m/s");
  positive(p.platen_servo_band, "platen_servo_band", "");
  positive(p.wall_servo_gain, "wall_servo_gain", "m/(s Pa)");
  positive(p.wall_max_speed, "wall_max_speed", "m/s");
  positive(p.equilibrium_ratio, "equilibrium_ratio", "");
  positive(p.axial_tolerance, "axial_tolerance", "");
  positive(p.time_step_fraction, "time_step_fraction", "");
  positive(p.max_speed, "max_speed", "m/s");
  if (!(p.max_overlap > 0 && p.max_overlap < 1))
    throw config_error(who + "max_overlap must lie in (0, 1), got " + std::to_string(p.max_overlap));
  if (!(p.hold_time >= 0)) throw config_error(who + "hold_time must be >= 0");
  if (!(p.max_hold_time >= p.hold_time))
    throw config_error(who + "max_hold_time must be at least hold_time, got " +
                       std::to_string(p.max_hold_time) + " s");
  if (p.time_step < 0) throw config_error(who + "time_step must be >= 0 (0: automatic)");
  if (!(p.pour_friction_scale >= 0 && p.pour_friction_scale <= 1))
    throw config_error(who + "pour_friction_scale must lie in [0, 1], got " +
                       std::to_string(p.pour_friction_scale));
  if (p.records_per_stage == 0) throw config_error(who + "records_per_stage must be >= 1");
  if (p.stroke >= 0.9 * p.specimen.amount && p.specimen.basis == amount_basis::height)
    throw config_error(who + "stroke " + std::to_string(p.stroke) + " m would crush the specimen of height " +
                       std::to_string(p.specimen.amount) + " m");
  for (real s : p.snapshot_strokes)
    if (!(s >= 0 && s <= p.stroke * (1 + 1e-9)))
      throw config_error(who + "snapshot stroke " + std::to_string(s) +
                         " m lies outside [0, stroke = " + std::to_string(p.stroke) + " m]");
  // The paper's rule: larger membrane particles leave gaps through which grains escape.
  const real r_min = smallest_radius(plan);
  if (p.membrane_particle_radius > r_min / 3 * (1 + 1e-9))
    throw config_error(who + "membrane_particle_radius " + std::to_string(p.membrane_particle_radius) +
                       " m exceeds a third of the smallest grain radius " + std::to_string(r_min) + " m");
}

/// The simulation's parameters: the time step (time_step, or time_step_fraction of the smaller
/// Rayleigh step of the smallest grain and of a membrane particle), gravity, threads, and the
/// domain and limits that stop a run at the step a grain escapes or explodes.
template <class Bond>
[[nodiscard]] granulartriax::simulation::simulation_params
simulation_params_of(const basic_triaxial_params<Bond>& p, const material::paper_materials& paper,
                     const std::vector<layer_plan>& plan) {
  real dt = p.time_step;
  if (dt == 0) {
    const auto& g = paper.table[paper.glass];
    const auto& mm = paper.table[paper.membrane];
    const real r_min = smallest_radius(plan);
    dt = p.time_step_fraction *
         std::min(integrate::rayleigh_time_step(r_min, g.youngs_modulus, g.poisson_ratio, g.density),
                  integrate::rayleigh_time_step(p.membrane_particle_radius, mm.youngs_modulus,
                                                mm.poisson_ratio, mm.density));
  }
  // A grain that leaves the mould's neighbourhood sideways or falls through the floor stops the
  // test at that step (a grain leaking out of the membrane is caught at the next record row).
  const auto& sp = p.specimen;
  const real reach = 2 * sp.mould_radius;
  granulartriax::simulation::simulation_params out{
      .time_step = dt, .gravity = vec3(0, 0, -p.gravity), .threads = p.threads};
  out.domain_min = vec3(sp.centre_x - reach, sp.centre_y - reach, sp.z_bottom - reach);
  out.domain_max = vec3(sp.centre_x + reach, sp.centre_y + reach, std::numeric_limits<real>::infinity());
  out.max_speed = p.max_speed;
  out.max_overlap = p.max_overlap;
  return out;
}

}  // namespace granulartriax::triaxial
