// SPDX-License-Identifier: MIT
// simulation_params: the settings of a simulation (time step, gravity, skin, fault limits).
#pragma once

#include <granulartriax/core/types.hpp>

#include <cstddef>
#include <limits>

namespace granulartriax::simulation {

/// Parameters of a simulation; every quantity in SI units.
struct simulation_params {
  real time_step = 0;                 ///< dt [s]; must not exceed max_time_step_fraction of the Rayleigh step
  vec3 gravity = vec3(0, 0, -9.81);   ///< [m/s^2]
  real skin = 0;                      ///< Verlet skin [m]; 0 means 0.3 x the smallest radius
  real max_time_step_fraction = 0.5;  ///< dt / (smallest Rayleigh step) allowed [-]
  real max_initial_overlap = 0.05;    ///< overlap / smaller radius allowed when the run starts [-]
  real max_overlap = 0.2;             ///< overlap / smaller radius that stops a run as unstable [-]
  std::size_t resort_interval = 20;   ///< neighbour rebuilds between spatial re-sorts (0: never)
  int threads = 0;                    ///< OpenMP threads; 0: the OpenMP default, or 1 below 2,000 particles
  bool check_finite = true;           ///< stop at the first step that produces a NaN or infinity
  /// The domain [m]: a particle whose centre leaves the box [domain_min, domain_max] stops the run
  /// at that step (infinite bounds: no check).
  vec3 domain_min = vec3::Constant(-std::numeric_limits<real>::infinity());
  vec3 domain_max = vec3::Constant(std::numeric_limits<real>::infinity());
  /// A particle faster than this stops the run at that step: a velocity that exploded [m/s].
  real max_speed = std::numeric_limits<real>::infinity();
  /// Keep a list of the particles near each wall (rebuilt with the neighbour list, or when a
  /// wall moved skin/2), so the wall kernels test only those; false tests every particle against
  /// every wall every step. The results are the same either way, bit for bit.
  bool wall_lists = true;
};

}  // namespace granulartriax::simulation
