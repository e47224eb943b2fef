// SPDX-License-Identifier: MIT
// The policy bundle a simulation is assembled from, and its defaults.
#pragma once

#include <granulartriax/contact/contact_model.hpp>
#include <granulartriax/integrate/velocity_verlet.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>

namespace granulartriax::simulation {

/// Defaults: the paper's contact law (eq. 1-5), velocity Verlet and the Verlet list. Users derive from it and
/// replace what they need:
///   struct frictionless : default_policies {
///     using contact_law = contact::contact_model<contact::hertz, contact::restitution_damping,
///                                                contact::no_tangential>;
///   };
///   simulation<frictionless> sim(...);
struct default_policies {
  using contact_law = contact::hertz_mindlin_rolling;
  using integrator = integrate::velocity_verlet;
  using neighbour_list = neighbour::verlet_list;
};

}  // namespace granulartriax::simulation
