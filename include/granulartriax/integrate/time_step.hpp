// SPDX-License-Identifier: MIT
// Time-step helpers: the Rayleigh step and the Hertz contact duration.
#pragma once

#include <granulartriax/contact/damping/restitution_damping.hpp>
#include <granulartriax/contact/normal/hertz.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace granulartriax::integrate {

/// Rayleigh time step dt_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766) [s], G = E / (2(1+nu)):
/// the time a Rayleigh wave takes to cross the sphere, the usual DEM stability scale.
/// \param radius [m] \param youngs_modulus [Pa] \param poisson_ratio [-] \param density [kg/m^3]
inline real rayleigh_time_step(real radius, real youngs_modulus, real poisson_ratio, real density) {
  const real g = youngs_modulus / (2 * (1 + poisson_ratio));
  return std::numbers::pi_v<real> * radius * std::sqrt(density / g) / (0.1631 * poisson_ratio + 0.8766);
}

/// Duration of an undamped Hertz impact, t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) [s]
/// (Johnson, Contact Mechanics, 1985). \param mass m* [kg] \param radius R* [m]
/// \param effective_youngs E* [Pa] \param speed relative approach speed [m/s]
inline real hertz_contact_time(real mass, real radius, real effective_youngs, real speed) {
  return 2.868 * std::pow(mass * mass / (radius * effective_youngs * effective_youngs * speed), 0.2);
}

/// The coefficient of restitution that a head-on Hertz impact with the paper's damping (eq. 1, 3)
/// gives when it is integrated as the simulation integrates it, velocity Verlet with the forces
/// at the half-step velocity, with time step `dt`; the input e would come back exactly with
/// dt -> 0. The bodies touch `start_phase` (in [0, 1)) of a step's approach after the first drift.
/// For the warning that a time step is too coarse for the restitution to hold.
/// \param mass m* [kg] \param radius R* [m] \param effective_youngs E* [Pa]
/// \param beta ln e / sqrt(ln^2 e + pi^2) [-] \param speed approach speed [m/s] \param dt [s]
inline real integrated_restitution(real mass, real radius, real effective_youngs, real beta, real speed,
                                   real dt, real start_phase) {
  const auto acceleration = [&](real overlap, real rate) {  // of the overlap, rate = d overlap / dt
    if (overlap <= 0) return real(0);
    const real stiffness = contact::hertz_stiffness(effective_youngs, radius, overlap);
    const real damping = contact::restitution_damping_coefficient(beta, stiffness, mass);
    return -(contact::hertz_force(effective_youngs, radius, overlap) + damping * rate) / mass;
  };
  real overlap = -speed * dt * start_phase, rate = speed, a = 0;
  bool touched = false;
  for (int step = 0; step < 10'000'000; ++step) {
    const real half = rate + a * dt / 2;
    overlap += half * dt;
    a = acceleration(overlap, half);
    rate = half + a * dt / 2;
    if (overlap > 0)
      touched = true;
    else if (touched)
      return -rate / speed;
  }
  return std::numeric_limits<real>::quiet_NaN();
}

/// The largest |e_dt - e| / e of integrated_restitution() over 16 start phases and the approach
/// speeds 0.1 and 1 m/s [-]: how far off a coarse time step puts the restitution, in the range
/// of impact speeds of pouring and settling grains.
inline real restitution_error(real mass, real radius, real effective_youngs, real restitution, real dt) {
  const real beta = material::restitution_beta(restitution);
  real worst = 0;
  for (real speed : {real(0.1), real(1)})
    for (int k = 0; k < 16; ++k) {
      const real e = integrated_restitution(mass, radius, effective_youngs, beta, speed, dt, k / real(16));
      if (!std::isfinite(e)) return std::numeric_limits<real>::infinity();  // the bodies never parted
      worst = std::max(worst, std::abs(e - restitution) / restitution);
    }
  return worst;
}

}  // namespace granulartriax::integrate
