// SPDX-License-Identifier: MIT
// The confine stage's rules (paper §3: the confinement is ramped up, then held until the specimen
// is at rest): when it ends, and the servo that holds the axial stress at P when it is isotropic.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/recorder.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace granulartriax::triaxial {

/// The confine stage's bounds, taken from the protocol's parameters.
struct confine_equilibrium {
  real pressure = 0;           ///< P [Pa]
  real equilibrium_ratio = 0;  ///< bound on the unbalanced-force ratio [-]
  real axial_tolerance = 0;    ///< bound on |sigma_a - P| / P under the isotropic servo [-]
  real max_hold_time = 0;      ///< [s] after the ramp; beyond it convergence_error
  axial_control axial = axial_control::fixed;

  template <class Params>
  [[nodiscard]] static confine_equilibrium of(const Params& p) {
    return {p.pressure, p.equilibrium_ratio, p.axial_tolerance, p.max_hold_time, p.axial};
  }

  /// |sigma_a - P| / P of a record row, sigma_a = its top-platen force over `area` [m^2].
  [[nodiscard]] real axial_error(const record_row& r, real area) const {
    return std::abs(r.top_force / area - pressure) / pressure;
  }

  /// Whether the row shows the specimen in equilibrium (`area` [m^2] the specimen's cross-section):
  /// unbalanced-force ratio <= equilibrium_ratio, the axial stress within axial_tolerance of P when the
  /// isotropic servo holds it, and `radial_ok` (the policy holding P as well as its control allows). Throws
  /// convergence_error, with every bound and value, when `time` [s] is past `time_limit` [s] and
  /// it is not; `who` names the test.
  [[nodiscard]] bool reached(const record_row& r, real area, bool radial_ok, real time, real time_limit,
                             const std::string& who) const {
    const bool balanced = r.unbalanced_force_ratio <= equilibrium_ratio;
    const real error = axial_error(r, area);
    const bool axial_ok = axial == axial_control::fixed || error <= axial_tolerance;
    if (balanced && axial_ok && radial_ok) return true;
    if (time > time_limit)
      throw convergence_error(who + ": no equilibrium " + std::to_string(max_hold_time) +
                              " s after the confinement ramp: unbalanced-force ratio " +
                              std::to_string(r.unbalanced_force_ratio) +
                              " (bound equilibrium_ratio = " + std::to_string(equilibrium_ratio) +
                              "), axial stress off P by " + std::to_string(100 * error) +
                              " % (bound axial_tolerance = " + std::to_string(100 * axial_tolerance) +
                              " %), applied pressure " + std::to_string(r.applied_pressure) + " Pa");
    return false;
  }
};

/// The isotropic servo's platen speed [m/s] from the axial force error: v = v_max clamp(e / band),
/// e = `force` - `target` [N] (upwards when the specimen pushes harder than the target asks),
/// `band` [N] the error at which it reaches `max_speed` [m/s].
[[nodiscard]] inline real axial_servo_speed(real force, real target, real band, real max_speed) {
  const real error = force - target;
  return max_speed * std::clamp(error / band, real(-1), real(1));
}

}  // namespace granulartriax::triaxial
