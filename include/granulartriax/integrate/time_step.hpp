// SPDX-License-Identifier: MIT
// Time-step helpers: the Rayleigh step and the Hertz contact duration.
#pragma once

#include <granulartriax/core/types.hpp>

#include <cmath>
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

} // namespace granulartriax::integrate
