// SPDX-License-Identifier: MIT
// The membrane calibration: a quasi-static uniaxial tensile test of a strip of the bonded
// lattice in the DEM (paper section 3.2), measuring the strip's stiffness from the grip forces.
#pragma once

#include <granulartriax/bond/attach.hpp>
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/bond/linear_bond.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/integrate/time_step.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/membrane/build.hpp>
#include <granulartriax/membrane/hexagonal_strip.hpp>
#include <granulartriax/membrane/lattice_stiffness.hpp>
#include <granulartriax/membrane/platen_tie.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::membrane {

/// How the strip is pulled. Durations are in periods T_1 of the strip's first longitudinal mode
/// (T_1 = 2 L / c, c = sqrt(E t / rho_A), from the lattice constants and the particles' mass per
/// unit area): they set the pace only, the measured force comes from the DEM alone.
struct strip_tensile_params {
  hexagonal_strip_params strip{};  ///< the strip (its material must be in the table passed)
  bond::linear_bond law{};         ///< the bond law under calibration
  real strain = 1e-3;              ///< final grip extension over the gauge length [-], > 0
  real loading_periods = 3;        ///< duration of the constant-speed pull [T_1], > 0
  real hold_periods = 4;           ///< duration of the hold at the final extension [T_1], >= 0
  /// Damping ratio of the first mode under the background drag [-], >= 0. The drag,
  /// -c m (v - v_ref) with c = 2 damping_ratio omega_1, acts on each free particle's velocity
  /// relative to the uniform stretching motion v_ref = (v_grip (x - x_0) / L, 0, 0) (and on its
  /// spin), so it damps oscillations and vanishes both in a uniform quasi-static pull and at rest:
  /// it does not enter the measured force.
  real damping_ratio = 1;
  real time_step_fraction = 0.5;  ///< time step over the membrane particles' Rayleigh step [-]
  std::size_t curve_points = 20;  ///< points of the force-extension curve during the pull
  int threads = 1;                ///< OpenMP threads of the simulation
};

/// What the tensile test measured, beside what the lattice theory predicts.
struct strip_tensile_result {
  strip_layout layout;                ///< the strip as built
  std::size_t bonds = 0;              ///< bonds formed
  std::vector<real> curve_extension;  ///< grip extension during the pull [m]
  std::vector<real> curve_force;      ///< force on the pulled grip along the pull, opposite sign [N]
  real extension = 0;                 ///< final grip extension Delta [m]
  real force = 0;                     ///< pull needed to hold Delta at the end of the hold [N]
  real reaction = 0;                  ///< force the fixed grip carries at the end [N] (= force at rest)
  real stiffness = 0;                 ///< measured strip stiffness K = force / extension [N/m]
  real loading_stiffness = 0;         ///< least-squares slope of the second half of the pull curve [N/m]
  lattice_moduli moduli;              ///< the lattice's constants for the law (lattice_stiffness.hpp)
  real derived_stiffness = 0;         ///< E t layout.width / layout.gauge_length [N/m]
  real nominal_stiffness = 0;         ///< E t W / L of the requested width and length [N/m]
  real time_step = 0;                 ///< [s]
  std::size_t steps = 0;              ///< DEM steps run
  real first_period = 0;              ///< T_1 [s]
};

/// Runs the paper's calibration test in the DEM: a flat hexagonal_strip, bonded with `p.law`,
/// without gravity, the contact law active between its particles (which touch at rest without
/// overlapping). The left grip (the first particle of every row) is fixed; the right grip
/// moves along +x at constant speed until the extension p.strain x gauge length, then holds
/// while the strip settles. The force is the sum over the pulled grip's particles of the DEM
/// force (bonds and contacts) along x; the stiffness is force / extension at the end of the hold.
/// Throws config_error on a parameter out of range (named).
/// \tparam Policies the simulation's policy bundle (the contact law between membrane particles)
template <class Policies = simulation::default_policies>
strip_tensile_result strip_tensile(const material::material_table& materials, const strip_tensile_params& p) {
  const std::string who = "granulartriax::membrane::strip_tensile: ";
  if (!(p.strain > 0) || !std::isfinite(p.strain)) throw config_error(who + "strain must be positive");
  if (!(p.loading_periods > 0) || !std::isfinite(p.loading_periods))
    throw config_error(who + "loading_periods must be positive");
  if (!(p.hold_periods >= 0) || !std::isfinite(p.hold_periods))
    throw config_error(who + "hold_periods must be >= 0");
  if (!(p.damping_ratio >= 0) || !std::isfinite(p.damping_ratio))
    throw config_error(who + "damping_ratio must be >= 0");
  if (!(p.time_step_fraction > 0)) throw config_error(who + "time_step_fraction must be positive");
  if (p.strip.material >= materials.size())
    throw config_error(who + "strip.material is not in the material table");
  p.law.validate();

  const hexagonal_strip strip(p.strip);
  strip_tensile_result out;
  out.layout = strip.layout();
  out.moduli = hexagonal_lattice_moduli(p.law);
  out.derived_stiffness = strip_stiffness(out.moduli, out.layout.width, out.layout.gauge_length);
  out.nominal_stiffness = strip_stiffness(out.moduli, p.strip.width, p.strip.length);

  const auto& mat = materials[p.strip.material];
  const real r = p.strip.particle_radius, a = out.layout.spacing;
  out.time_step = p.time_step_fraction *
                  integrate::rayleigh_time_step(r, mat.youngs_modulus, mat.poisson_ratio, mat.density);
  const real mass = mat.density * 4 / 3 * std::numbers::pi_v<real> * r * r * r;
  const real areal_density = mass / (a * out.layout.row_pitch);
  const real wave_speed = std::sqrt(out.moduli.youngs_thickness / areal_density);
  const real length = out.layout.gauge_length;
  const real omega1 = std::numbers::pi_v<real> * wave_speed / length;
  out.first_period = 2 * std::numbers::pi_v<real> / omega1;
  const real drag = 2 * p.damping_ratio * omega1;

  simulation::simulation<Policies> sim(materials,
                                       {.time_step = out.time_step,
                                        .gravity = vec3::Zero(),
                                        .max_time_step_fraction = std::max<real>(0.5, p.time_step_fraction),
                                        .threads = p.threads});
  bond::bond_list bonds;
  out.bonds = build(sim, strip, bonds).bonds;
  bond::attach(sim, bonds, p.law);

  const std::size_t load_steps = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(p.loading_periods * out.first_period / out.time_step)));
  const std::size_t hold_steps =
      static_cast<std::size_t>(std::ceil(p.hold_periods * out.first_period / out.time_step));
  const real target = p.strain * length;
  const real speed = target / (static_cast<real>(load_steps) * out.time_step);
  const real x0 = p.strip.origin.x() + a / 4;  // mean x of the zig-zag left grip
  real grip_speed = speed;
  sim.add_force_hook([&grip_speed, drag, x0, length](simulation::simulation<Policies>& s) {
    storage::particle_store& st = s.particles();
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (st.groups[k] & storage::group_fixed) continue;
      const real m = 1 / st.inv_mass[k], inertia = 1 / st.inv_inertia[k];
      const vec3 v_ref(grip_speed * (st.position.x[k] - x0) / length, 0, 0);
      st.force.add(k, -drag * m * (st.velocity(k) - v_ref));
      st.torque.add(k, -drag * inertia * st.angular_velocity(k));
    }
  });

  auto pulled_force = [&]() {
    const storage::particle_store& st = sim.particles();
    real f = 0, g = 0;
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (st.groups[k] & storage::group_top_ring) f -= st.force.x[k];     // what the grip must pull
      if (st.groups[k] & storage::group_bottom_ring) g += st.force.x[k];  // what the fixed grip holds back
    }
    return std::pair<real, real>(f, g);
  };
  auto extension = [&]() {
    const storage::particle_store& st = sim.particles();
    real x = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < st.size(); ++k)
      if (st.groups[k] & storage::group_top_ring) {
        x += st.position.x[k];
        ++n;
      }
    return x / static_cast<real>(n);
  };
  const real x_right0 = extension();

  set_group_velocity(sim.particles(), storage::group_top_ring, vec3(speed, 0, 0));
  const std::size_t every = std::max<std::size_t>(1, load_steps / std::max<std::size_t>(1, p.curve_points));
  for (std::size_t s = 1; s <= load_steps; ++s) {
    sim.step();
    if (s % every == 0 || s == load_steps) {
      out.curve_extension.push_back(extension() - x_right0);
      out.curve_force.push_back(pulled_force().first);
    }
  }
  grip_speed = 0;
  set_group_velocity(sim.particles(), storage::group_top_ring, vec3::Zero());
  sim.run(hold_steps);
  out.steps = load_steps + hold_steps;

  out.extension = extension() - x_right0;
  const auto [f, g] = pulled_force();
  out.force = f;
  out.reaction = g;
  out.stiffness = f / out.extension;
  // Slope of the second half of the pull.
  const std::size_t n = out.curve_force.size(), start = n / 2;
  real sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = start; k < n; ++k) {
    sx += out.curve_extension[k];
    sy += out.curve_force[k];
    sxx += out.curve_extension[k] * out.curve_extension[k];
    sxy += out.curve_extension[k] * out.curve_force[k];
  }
  const real m = static_cast<real>(n - start);
  const real den = m * sxx - sx * sx;
  out.loading_stiffness = den > 0 ? (m * sxy - sx * sy) / den : 0;
  return out;
}

}  // namespace granulartriax::membrane
