// SPDX-License-Identifier: MIT
// The fault check of a step: a branch-free scan of each block for non-finite values and for
// particles beyond the domain or max_speed, and the messages that name the culprit.
#pragma once

#include <granulartriax/contact/pair_forces.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/simulation/params.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace granulartriax::simulation {

/// What the fault scan of a block found: the OR of the bit patterns of x - x over positions,
/// velocities and spins (zero only if every value is finite), and how many particles are beyond
/// the domain or max_speed.
struct fault_scan {
  std::uint64_t non_finite_bits = 0;
  std::size_t beyond = 0;
  // With a drift ahead (simulation::advance()): the particles that then stood skin/2 or more
  // from where the list was built, and whether a fault kept some from drifting.
  std::size_t drifted_beyond = 0;
  bool drift_skipped = false;
  // ... the largest |v|^2 after the drift's kick [m^2/s^2], and with ahead_mode::exact the
  // largest squared move since the list was built [m^2].
  real largest_speed2 = 0, largest_move2 = 0;
};

/// Whether a domain bound or max_speed is set.
[[nodiscard]] inline bool bounds_active(const simulation_params& params) {
  return params.domain_min.array().isFinite().any() || params.domain_max.array().isFinite().any() ||
         std::isfinite(params.max_speed);
}

/// The fault scan of particles [begin, end): loops without a branch, which the compiler
/// vectorises; the culprit is looked up (check_faults()) only when they found one.
[[nodiscard]] inline fault_scan scan_faults(const storage::particle_store& s, const simulation_params& params,
                                            std::size_t begin, std::size_t end, bool bounds) {
  fault_scan f;
  if (bounds) {
    const vec3 lo = params.domain_min, hi = params.domain_max;
    const real v2 = params.max_speed * params.max_speed;
    const real *x = s.position.x.data(), *y = s.position.y.data(), *z = s.position.z.data();
    const real *vx = s.velocity.x.data(), *vy = s.velocity.y.data(), *vz = s.velocity.z.data();
    std::size_t beyond = 0;
    for (std::size_t i = begin; i < end; ++i)
      // Integer ORs, not ||: no branch, so the loop vectorises.
      beyond += static_cast<std::size_t>(int(x[i] < lo.x()) | int(x[i] > hi.x()) | int(y[i] < lo.y()) |
                                         int(y[i] > hi.y()) | int(z[i] < lo.z()) | int(z[i] > hi.z()) |
                                         int(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i] > v2));
    f.beyond = beyond;
  }
  if (params.check_finite) {
    // x - x is +0 for a finite x and NaN otherwise.
    const real* v[9] = {
        s.position.x.data(),         s.position.y.data(),         s.position.z.data(),
        s.velocity.x.data(),         s.velocity.y.data(),         s.velocity.z.data(),
        s.angular_velocity.x.data(), s.angular_velocity.y.data(), s.angular_velocity.z.data()};
    std::uint64_t bits = 0;
    for (std::size_t i = begin; i < end; ++i)
      for (const real* a : v) bits |= std::bit_cast<std::uint64_t>(a[i] - a[i]);
    f.non_finite_bits = bits;
  }
  return f;
}

/// "particle A and particle B" (user ids, the smaller first: which of the two owns the
/// neighbour-list entry is not the user's business) or "particle A and a wall".
[[nodiscard]] inline std::string worst_contact_text(const storage::particle_store& s,
                                                    const contact::kernel_stats& w, bool pair) {
  const particle_id a = s.id[w.worst_i];
  if (!pair) return "particle " + std::to_string(a) + " and a wall";
  const particle_id b = s.id[w.worst_j];
  return "particle " + std::to_string(std::min(a, b)) + " and particle " + std::to_string(std::max(a, b));
}

/// Throws for the first particle beyond the domain or max_speed (a scan counted one).
inline void throw_out_of_bounds(const storage::particle_store& s, const simulation_params& params,
                                std::size_t step, real time) {
  const vec3 lo = params.domain_min, hi = params.domain_max;
  const real v2 = params.max_speed * params.max_speed;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const vec3 p = s.position(i), v = s.velocity(i);
    const std::string at = "granulartriax::simulation: at step " + std::to_string(step) +
                           " (t = " + std::to_string(time) + " s) particle " + std::to_string(s.id[i]);
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any())
      throw instability_error(at + " left the domain: at (" + std::to_string(p.x()) + ", " +
                              std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") m");
    if (v.squaredNorm() > v2)
      throw instability_error(at + " moves at " + std::to_string(v.norm()) +
                              " m/s, above max_speed = " + std::to_string(params.max_speed) +
                              " m/s: the velocities exploded (time step too large?)");
  }
}

/// Throws instability_error for the fault a step found: an overlap above max_overlap (the worst
/// of the pair and wall contacts), a particle beyond the domain or max_speed, a non-finite value;
/// in that order, naming the particles, the step and the time [s].
inline void check_faults(const storage::particle_store& s, const simulation_params& params,
                         const contact::kernel_stats& pair_stats, const contact::kernel_stats& wall_stats,
                         std::span<const fault_scan> scans, std::size_t step, real time) {
  const bool pair = pair_stats.worst_overlap_ratio >= wall_stats.worst_overlap_ratio;
  const contact::kernel_stats& w = pair ? pair_stats : wall_stats;
  if (w.worst_overlap_ratio > params.max_overlap)
    throw instability_error(
        "granulartriax::simulation: at step " + std::to_string(step) + " (t = " + std::to_string(time) +
        " s) " + worst_contact_text(s, w, pair) + " overlap by " + std::to_string(w.worst_overlap_ratio) +
        " of the smaller radius, above max_overlap = " + std::to_string(params.max_overlap) +
        "; a time step too large or a velocity that exploded does this, and so does a load that the"
        " contact's stiffness carries only at a larger overlap (a soft particle pinched against a fixed "
        "one)");
  fault_scan found;
  for (const fault_scan& f : scans) {
    found.non_finite_bits |= f.non_finite_bits;
    found.beyond += f.beyond;
  }
  if (found.beyond > 0) throw_out_of_bounds(s, params, step, time);
  if (found.non_finite_bits != 0)
    for (std::size_t i = 0; i < s.size(); ++i)
      if (!s.position(i).allFinite() || !s.velocity(i).allFinite() || !s.angular_velocity(i).allFinite())
        throw instability_error("granulartriax::simulation: at step " + std::to_string(step) + " particle " +
                                std::to_string(s.id[i]) + " has a non-finite position or velocity");
}

}  // namespace granulartriax::simulation
